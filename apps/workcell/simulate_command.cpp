// workcell simulate SCENARIO [--set key=value]... [--out DIR]
// A scenario with a [line] table is a production line (docs/line.md): parts.csv and summary.json.
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "exit_status.hpp"
#include "options.hpp"
#include "run_outputs.hpp"
#include "run_record.hpp"
#include "workcell/line/line_scenario.hpp"
#include "workcell/line/line_simulation.hpp"
#include "workcell/line/output.hpp"
#include "workcell/report/line_report.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"

namespace workcell::cli {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string out;
  bool quiet = false;
};

// A line's report draws its first parts only: a chart of 10,000 parts would be neither readable
// nor small.
constexpr std::size_t kChartedParts = 200;

// A line's outcome is its figures: parts missed are a result, not a failure, so it exits ok.
void run_line(const SimulateOptions& o) {
  const auto line = line::load_line_scenario(o.scenario, o.overrides);
  const std::filesystem::path dir =
      o.out.empty() ? default_output_directory(line.output_directory, o.overrides) : std::filesystem::path(o.out);
  check_output_directory(dir);
  nlohmann::ordered_json summary;
  // The records go to parts.csv as the run finishes each: a long line runs in flat memory.
  write_output_directory(dir, [&](const std::filesystem::path& fresh) {
    std::ofstream parts(fresh / "parts.csv", std::ios::binary);
    line::write_parts_csv_header(parts);
    std::vector<line::PartRecord> charted;  // the report's charts: the first parts
    const auto result = line::simulate_line(line, [&](const line::PartRecord& r) {
      line::write_parts_csv_row(r, line, parts);
      if (charted.size() < kChartedParts) charted.push_back(r);
    });
    parts.close();
    if (!parts) throw std::runtime_error("cannot write " + (fresh / "parts.csv").string());
    summary = line::line_summary_json(result);
    write_file(fresh / "summary.json", summary.dump(2) + "\n");
    write_file(fresh / "report.html", report::line_report_html(result, charted, summary));
    write_file(fresh / "run.json", run_json({o.scenario, o.overrides, line.inputs}, ExitStatus::ok));
  });
  if (o.quiet) return;
  const auto& l = summary["line"];
  fmt::print("{}: {} parts: {} served, {} missed, {} rejected; {:.3f} parts/min ({})\n", line.name,
             l["parts_arrived"].get<int>(), l["parts_served"].get<int>(), l["parts_missed"].get<int>(),
             l["parts_rejected"].get<int>(), l["parts_per_minute"].get<double>(),
             summary["allocation"].get<std::string>());
  fmt::print("  wrote {}\n", dir.string());
}

void run_simulate(const SimulateOptions& o) {
  if (line::is_line_scenario(o.scenario)) return run_line(o);
  // Everything is checked before anything runs or is written.
  const auto scenario = sim::load_scenario(o.scenario, o.overrides);
  const std::filesystem::path dir =
      o.out.empty() ? default_output_directory(scenario.output.directory, o.overrides) : std::filesystem::path(o.out);
  check_output_directory(dir);
  const auto run = sim::simulate(scenario);
  write_run_outputs(dir, run, {o.scenario, o.overrides, scenario.inputs}, o.quiet);
  // Anything but a cycle that met its tolerances is said by the exit status too.
  exit_with(run_exit_status(run.summary));
}

}  // namespace

void register_simulate_command(CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  auto* cmd =
      app.add_subcommand("simulate", "Simulate one operating cycle of a cell and write trace, summary and report");
  cmd->add_option("scenario", opts->scenario, "Scenario file (TOML)")->required();
  add_overrides_option(cmd, opts->overrides);
  cmd->add_option("--out", opts->out,
                  "Output directory (default: the scenario's output.directory, +HASH of the overrides with --set)");
  cmd->add_flag("--quiet", opts->quiet, "Print nothing on success");
  cmd->callback([opts] { run_simulate(*opts); });
}

}  // namespace workcell::cli
