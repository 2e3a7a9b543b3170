#pragma once
// The vision task of a scenario away from the sensor link, meeting the link thread over Cyclone
// DDS (task_host.hpp; docs/runtime.md, "The placement file"). The link thread publishes the camera
// port as it saw it at every sensor state (belt counts, the detector's event, the camera
// station's analysis of a new part); the host releases the task on each such sample, as simulate
// releases it on every fine step, and publishes the task's newest report with the sample it
// answers, which the cycle task reads as it would the task's own channel.
#include <atomic>

#include "workcell/remote/task_host.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::remote {

// Runs until the link thread's camera writer goes away, `stop` is set, or nothing arrives within
// join_timeout.
HostReport run_vision_host(const sim::Scenario& scenario, const HostOptions& options,
                           const std::atomic<bool>* stop = nullptr);

}  // namespace workcell::remote
