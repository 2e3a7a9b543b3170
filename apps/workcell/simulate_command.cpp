// workcell simulate SCENARIO [--set key=value]... [--out DIR]
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "exit_status.hpp"
#include "options.hpp"
#include "run_outputs.hpp"
#include "run_record.hpp"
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

void run_simulate(const SimulateOptions& o) {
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
