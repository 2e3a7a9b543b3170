// workcell cell serve SCENARIO --listen 127.0.0.1:PORT [--command-timeout-periods N] [--fifo-priority N] [--cpu N]...
#include <fmt/core.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "workcell/remote/emulator.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::cli {

namespace {

struct ServeOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string listen = "127.0.0.1:0";
  int command_timeout_periods = 2;
  std::optional<int> fifo_priority;
  std::vector<int> cpus;
};

void serve(const ServeOptions& o) {
  const auto scenario = sim::load_scenario(o.scenario, o.overrides);
  remote::EmulatorOptions options;
  options.listen = link::LoopbackAddress::parse(o.listen);
  options.command_timeout_periods = static_cast<std::uint16_t>(o.command_timeout_periods);
  options.fifo_priority = o.fifo_priority;
  options.cpus = o.cpus;
  const auto report = remote::serve(scenario, options, [](std::uint16_t port) {
    // The line a script waits for (with port 0, the port the system chose).
    fmt::print("listening on 127.0.0.1:{}\n", port);
    std::fflush(stdout);
  });
  for (const auto& m : report.missed)
    fmt::print("  missed period {}: {}\n", m.period,
               m.answer_after_ms ? fmt::format("its command came {:.1f} ms after the state", *m.answer_after_ms)
                                 : std::string("no command for it came"));
  const auto& c = report.counters;
  fmt::print("cell: {} ({} robot periods; commands applied {}, missed {}, late {}, refused {})\n", report.end,
             report.periods, report.commands_applied, report.commands_missed, report.commands_late,
             report.commands_refused);
  fmt::print("  from the controller: {} datagrams, {} accepted; dropped: {} malformed, {} bad checksum, {} wrong "
             "version, {} duplicate, {} out of order, {} late, {} foreign\n",
             c.received, c.accepted, c.malformed, c.bad_checksum, c.wrong_version, c.duplicate, c.out_of_order, c.late,
             c.foreign);
  if (report.command_timeout)
    fmt::print("  robot stopped in period {} (t = {:.3f} s), the last command applied in period {}: no valid command "
               "for {} periods; it held its position\n",
               *report.stop_period, *report.timeout_time, report.last_command_period.value_or(0),
               o.command_timeout_periods);
}

}  // namespace

void register_cell_command(CLI::App& app) {
  auto* cell =
      app.add_subcommand("cell", "The cell emulator: a scenario's simulated cell in real time behind the links");
  cell->require_subcommand(1);
  auto opts = std::make_shared<ServeOptions>();
  auto* cmd = cell->add_subcommand("serve", "Serve the cell to one controller (docs/protocol.md) until it says bye");
  cmd->add_option("scenario", opts->scenario, "Scenario file (TOML)")->required();
  add_overrides_option(cmd, opts->overrides);
  cmd->add_option("--listen", opts->listen, "127.0.0.1:PORT to listen on (0: any free port; loopback only)");
  cmd->add_option("--command-timeout-periods", opts->command_timeout_periods,
                  "Periods without a valid command before the robot holds and reports a fault")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--fifo-priority", opts->fifo_priority, "SCHED_FIFO priority 1-99 (where permitted)")
      ->check(CLI::Range(1, 99));
  cmd->add_option("--cpu", opts->cpus, "Pin the cell's thread to this CPU (repeatable)");
  cmd->callback([opts] { serve(*opts); });
}

}  // namespace workcell::cli
