// workcell run SCENARIO [--set key=value]... [--out DIR] [--fifo-priority N] [--cpu N]... [--lock-memory] [--stats]
#include <fmt/core.h>

#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "run_outputs.hpp"
#include "workcell/remote/remote_controller.hpp"
#include "workcell/runtime/runtime.hpp"
#include "workcell/sim/realtime.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::cli {

namespace {

struct RunOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string out;
  std::string cell;
  std::uint32_t chaos_packets = 0;
  std::optional<int> fifo_priority;
  std::vector<int> cpus;
  bool lock_memory = false;
  bool stats = false;
  bool quiet = false;
};

double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

void print_stats(const runtime::RunSnapshot& rt) {
  for (const auto& t : rt.threads) {
    fmt::print("  thread {} every {:.3f} ms: {} releases, {} missed; wake-up latency p50 {:.1f} µs, p99 {:.1f} µs, "
               "max {:.1f} µs\n",
               t.name, static_cast<double>(t.period_ns) * 1e-6, t.releases, t.missed_releases,
               us(t.wake_latency.percentile_ns(0.5)), us(t.wake_latency.percentile_ns(0.99)),
               us(t.wake_latency.max_ns));
    for (const auto& task : t.tasks)
      fmt::print("    {:<14} execution p50 {:.1f} µs, p99 {:.1f} µs, max {:.1f} µs; {} overruns\n", task.name,
                 us(task.execution.percentile_ns(0.5)), us(task.execution.percentile_ns(0.99)),
                 us(task.execution.max_ns), task.overruns);
  }
}

void run_against_cell(const RunOptions& o, const sim::Scenario& scenario, const std::filesystem::path& dir) {
  remote::RemoteOptions options;
  options.cell = link::LoopbackAddress::parse(o.cell);
  options.chaos_packets = o.chaos_packets;
  const auto result = remote::run_against_cell(scenario, options);
  write_run_outputs(dir, result.run, o.quiet);
  const auto& c = result.counters;
  nlohmann::ordered_json j;
  j["format"] = "workcell-runtime-1";
  j["mode"] = "cell link";
  j["cell"] = o.cell;
  j["robot_states"] = result.states;
  j["commands"] = result.commands;
  j["chaos_packets"] = result.chaos_packets;
  j["resent_commands"] = result.resent_commands;
  j["state_to_command"] = runtime::to_json(result.state_to_command);
  j["link"] = {{"received", c.received},
               {"accepted", c.accepted},
               {"malformed", c.malformed},
               {"bad_checksum", c.bad_checksum},
               {"wrong_version", c.wrong_version},
               {"duplicate", c.duplicate},
               {"out_of_order", c.out_of_order},
               {"late", c.late},
               {"foreign", c.foreign}};
  j["link_lost"] = result.link_lost ? nlohmann::ordered_json(*result.link_lost) : nlohmann::ordered_json(nullptr);
  write_file(dir / "runtime.json", j.dump(2) + "\n");
  if (!o.quiet && o.stats) fmt::print("  state to command: {}\n", j["state_to_command"].dump());
}

void run_realtime(const RunOptions& o) {
  const auto scenario = sim::load_scenario(o.scenario, o.overrides);
  const std::filesystem::path dir = o.out.empty() ? scenario.output.directory : o.out;
  if (!o.cell.empty()) return run_against_cell(o, scenario, dir);
  sim::RealtimeOptions options;
  options.fifo_priority = o.fifo_priority;
  options.cpus = o.cpus;
  options.lock_memory = o.lock_memory;
  const auto result = sim::run_realtime(scenario, options);
  write_run_outputs(dir, result.run, o.quiet);
  write_file(dir / "runtime.json", runtime::to_json(result.runtime).dump(2) + "\n");
  if (o.quiet) return;
  // Said once, clearly: what this machine did not allow (CI runs without real-time privileges).
  for (const auto& line : result.runtime.not_applied) fmt::print("  not applied: {}\n", line);
  if (o.stats) print_stats(result.runtime);
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand(
      "run", "Run the controller in real time: against a cell emulator (--cell), or by default against the simulated "
             "cell stepped in real time in this process");
  cmd->add_option("scenario", opts->scenario, "Scenario file (TOML)")->required();
  cmd->add_option("--set", opts->overrides, "Override a scenario key")->take_all();
  cmd->add_option("--out", opts->out, "Output directory (default: the scenario's output.directory)");
  cmd->add_option("--cell", opts->cell, "127.0.0.1:PORT of a cell emulator (workcell cell serve) to run against");
  cmd->add_option("--chaos-packets", opts->chaos_packets,
                  "With --cell: also send this many bad packets (replayed, reordered, corrupted, truncated, other "
                  "version) beside the commands, to test the cell's guard");
  cmd->add_option("--fifo-priority", opts->fifo_priority, "SCHED_FIFO priority 1-99 (where permitted)")
      ->check(CLI::Range(1, 99));
  cmd->add_option("--cpu", opts->cpus, "Pin the cell thread to this CPU (repeatable)");
  cmd->add_flag("--lock-memory", opts->lock_memory, "Lock the process's memory (mlockall, where permitted)");
  cmd->add_flag("--stats", opts->stats, "Print the per-task statistics of runtime.json");
  cmd->add_flag("--quiet", opts->quiet, "Print nothing on success");
  cmd->callback([opts] { run_realtime(*opts); });
}

}  // namespace workcell::cli
