#pragma once
// The feedback task of a scenario away from the robot link, meeting the link thread over Cyclone
// DDS (task_host.hpp; docs/runtime.md, "The placement file"). The link thread publishes the
// cycle's status every sample and the joint counters at each of the feedback task's releases; the
// host releases the task on each counters sample, once the status of the same sample is in (the
// order simulate releases them in), and publishes its results, which the path task reads as it
// would the task's own channel.
#include <atomic>
#include <cstdint>

#include "workcell/remote/task_host.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::remote {

struct FeedbackHostReport : HostReport {
  std::uint64_t status_waits = 0;  // releases whose cycle status arrived after the counters
  std::uint64_t stale_status = 0;  // releases run with an older status: none came within a period
};

// Runs until the link thread's counters writer goes away, `stop` is set, or nothing arrives within
// join_timeout. Throws config::Error when the scenario has no feedback loop.
FeedbackHostReport run_feedback_host(const sim::Scenario& scenario, const HostOptions& options,
                                     const std::atomic<bool>* stop = nullptr);

}  // namespace workcell::remote
