#include "run_outputs.hpp"

#include <fmt/core.h>

#include <fstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "workcell/report/run_report.hpp"
#include "workcell/sim/output.hpp"

namespace workcell::cli {

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

int run_exit_status(const sim::Summary& summary) {
  constexpr std::pair<std::string_view, int> kStatuses[] = {
      {"ok", 0}, {"degraded", 3}, {"failed", 4}, {"refused", 5}, {"aborted", 6}, {"timeout", 7}, {"fault", 8}};
  for (const auto& [status, code] : kStatuses)
    if (summary.status == status) return code;
  return 1;
}

void write_run_outputs(const std::filesystem::path& dir, const sim::RunResult& run, bool quiet) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream trace(dir / "trace.csv", std::ios::binary);
    sim::write_trace_csv(run.trace, trace);
    if (!trace) throw std::runtime_error("cannot write " + (dir / "trace.csv").string());
  }
  const auto summary = sim::summary_json(run);
  write_file(dir / "summary.json", summary.dump(2) + "\n");
  if (run.scenario.output.html_report) write_file(dir / "report.html", report::run_report_html(run, summary));
  if (quiet) return;
  const auto& s = run.summary;
  fmt::print("{}: {}{}\n", run.scenario.name, s.status, s.reason.empty() ? "" : " (" + s.reason + ")");
  if (s.interception_time)
    fmt::print("  interception at t = {:.3f} s, x = {:.1f} mm; productive space {:.0f} mm\n", *s.interception_time,
               s.interception_point->x() * 1e3, *s.productive_space * 1e3);
  if (s.sync_error)
    fmt::print("  synchronisation error (x): max {:.3f} mm, rms {:.3f} mm, final {:.3f} mm\n", s.sync_error->max * 1e3,
               s.sync_error->rms * 1e3, s.sync_error->final * 1e3);
  fmt::print("  wrote {}\n", dir.string());
}

}  // namespace workcell::cli
