#include "run_outputs.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string_view>

#include "workcell/report/run_report.hpp"
#include "workcell/sim/output.hpp"

namespace workcell::cli {

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

namespace fs = std::filesystem;

namespace {

// What a run leaves in its directory (runtime.json: `workcell run`): a directory holding anything
// else is not replaced.
constexpr std::string_view kRunFiles[] = {"trace.csv",    "summary.json", "report.html",
                                          "runtime.json", "run.json",     "parts.csv"};

// The output directory without a trailing separator, so that its name and parent are its own.
fs::path normal(const fs::path& dir) {
  auto d = dir.lexically_normal();
  if (d.filename().empty()) d = d.parent_path();
  return d;
}

// A sibling of `dir` for this process's files on their way in or out.
fs::path sibling(const fs::path& dir, std::string_view what) {
  return dir.parent_path() / fmt::format(".{}.{}-{}", dir.filename().string(), what, ::getpid());
}

[[noreturn]] void cannot(const fs::path& dir, const std::string& why) {
  throw std::runtime_error(fmt::format("cannot write the run's files to {}: {}", dir.string(), why));
}

// Puts `fresh` where `dir` is: in one step (renameat2's exchange) where the file system allows,
// else the old directory aside and the new one in. The old run is removed afterwards.
void replace_directory(const fs::path& fresh, const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::rename(fresh, dir);
    return;
  }
  if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(fresh, ec);  // the previous run, now under the temporary name
    return;
  }
  const auto old = sibling(dir, "previous");
  fs::remove_all(old, ec);
  fs::rename(dir, old);
  fs::rename(fresh, dir);
  fs::remove_all(old, ec);
}

}  // namespace

void check_output_directory(const fs::path& out) {
  const auto dir = normal(out);
  const auto name = dir.filename().string();
  if (name.empty() || name == "." || name == "..") cannot(out, "name a directory of its own (not . or ..)");
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) cannot(out, "it exists and is not a directory");
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const auto file = entry.path().filename().string();
      if (std::ranges::find(kRunFiles, file) == std::end(kRunFiles))
        cannot(out, fmt::format("it holds {}, which is not a run's file; give an empty or new directory", file));
    }
    if (ec) cannot(out, ec.message());
  }
  // Where the run's files are written first: it must be possible to make a directory there.
  const auto parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  fs::create_directories(parent, ec);
  if (ec) cannot(out, fmt::format("cannot create {}: {}", parent.string(), ec.message()));
  const auto probe = sibling(dir, "check");
  fs::remove_all(probe, ec);
  if (!fs::create_directory(probe, ec) || ec)
    cannot(out, fmt::format("cannot create a directory in {}: {}", parent.string(), ec.message()));
  fs::remove(probe, ec);
}

void write_output_directory(const fs::path& out, const std::function<void(const fs::path&)>& write) {
  check_output_directory(out);
  const auto dir = normal(out);
  // Written beside the directory and renamed into place: it holds one run's complete files, or the
  // previous run's untouched.
  const auto fresh = sibling(dir, "partial");
  std::error_code ec;
  fs::remove_all(fresh, ec);
  try {
    fs::create_directory(fresh);
    write(fresh);
    replace_directory(fresh, dir);
  } catch (const std::exception& e) {
    fs::remove_all(fresh, ec);
    cannot(out, e.what());
  }
}

void write_run_outputs(const fs::path& out, const sim::RunResult& run, const RunRecord& record, bool quiet,
                       const std::string& runtime_json) {
  write_output_directory(out, [&](const fs::path& fresh) {
    {
      std::ofstream trace(fresh / "trace.csv", std::ios::binary);
      sim::write_trace_csv(run.trace, trace);
      if (!trace) throw std::runtime_error("cannot write " + (fresh / "trace.csv").string());
    }
    const auto summary = sim::summary_json(run);
    write_file(fresh / "summary.json", summary.dump(2) + "\n");
    if (run.scenario.output.html_report) write_file(fresh / "report.html", report::run_report_html(run, summary));
    if (!runtime_json.empty()) write_file(fresh / "runtime.json", runtime_json);
    write_file(fresh / "run.json", run_json(record, run_exit_status(run.summary)));
  });
  if (quiet) return;
  const auto& s = run.summary;
  fmt::print("{}: {}{}\n", run.scenario.name, s.status, s.reason.empty() ? "" : " (" + s.reason + ")");
  if (s.interception_time)
    fmt::print("  interception at t = {:.3f} s, x = {:.1f} mm; productive space {:.0f} mm\n", *s.interception_time,
               s.interception_point->x() * 1e3, *s.productive_space * 1e3);
  if (s.sync_error)
    fmt::print("  synchronisation error (x): max {:.3f} mm, rms {:.3f} mm, final {:.3f} mm\n", s.sync_error->max * 1e3,
               s.sync_error->rms * 1e3, s.sync_error->final * 1e3);
  if (s.drift && s.drift->estimate) {
    const auto& e = *s.drift->estimate;
    if (e.ok())
      fmt::print("  wrist camera at t = {:.3f} s: drift ({:.2f}, {:.2f}) mm, {:.2f} deg{}\n", *s.drift->frame_time,
                 e.translation_mm.x(), e.translation_mm.y(), e.rotation_rad * 180 / 3.14159265358979323846,
                 run.scenario.controller.drift->apply ? ", corrected" : ", not corrected");
    else
      fmt::print("  wrist camera at t = {:.3f} s: {}\n", *s.drift->frame_time, vision::describe(e.refusal));
  }
  fmt::print("  wrote {}\n", out.string());
}

}  // namespace workcell::cli
