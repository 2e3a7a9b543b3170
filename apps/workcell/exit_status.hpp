#pragma once
// The exit statuses of every sub-command, one table (docs/cli.md#exit-status).
#include <string_view>

#include "workcell/sim/simulation.hpp"

namespace workcell::cli {

enum class ExitStatus : int {
  ok = 0,
  error = 1,      // the work could not be done: a file not written, the system refused, a bug
  bad_input = 2,  // the command line, a scenario, cell, robot file, image or --set refused; nothing ran
  degraded = 3,
  failed = 4,
  refused = 5,  // no solution: a run refused before moving, an infeasible cell, an unreachable pose
  aborted = 6,
  timeout = 7,
  fault = 8,
};

constexpr int code(ExitStatus s) { return static_cast<int>(s); }

// The exit status of a run by its summary's status (docs/formats.md#summaryjson).
ExitStatus run_exit_status(const sim::Summary& summary);

// Ends the sub-command with `status` (through CLI11, which prints nothing for it); returns when ok.
void exit_with(ExitStatus status);

}  // namespace workcell::cli
