#pragma once
// The simulated cell and its controller in real time, in this process: one periodic thread at the
// plant's fine step runs, in order, the plant's sensing, the controller's tasks (each at its own
// period) and the plant's advance, waking on absolute deadlines (runtime::PeriodicThread). The
// simulated plant is the clock of its world: the tasks are released on its time, so the trace and
// summary are those of simulate() however late a wake-up; the runtime's statistics say how late.
#include <optional>
#include <vector>

#include "workcell/runtime/runtime.hpp"
#include "workcell/sim/simulation.hpp"

namespace workcell::sim {

struct RealtimeOptions {
  std::optional<int> fifo_priority;  // SCHED_FIFO 1..99 where permitted
  std::vector<int> cpus;             // affinity
  bool lock_memory = false;          // mlockall where permitted (never under a sanitizer: its shadow memory)
  runtime::OverrunPolicy overrun{3, 16, runtime::OverrunAction::warn};
};

struct RealtimeRun {
  RunResult run;
  runtime::RunSnapshot runtime;
};

RealtimeRun run_realtime(const Scenario& scenario, const RealtimeOptions& options = {});

}  // namespace workcell::sim
