#pragma once
// The feedback task of a scenario away from the robot link: in a process of its own (`workcell run
// --placement FILE --process NAME`, started by the link process) or on a thread of the link
// process, meeting the link thread over Cyclone DDS (docs/runtime.md, "The placement file"). The
// link thread publishes the cycle's status every sample and the joint counters at each of the
// feedback task's releases; the host releases the task on each counters sample, once the status of
// the same sample is in (the order simulate releases them in), and publishes its results, which
// the path task reads as it would the task's own channel.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "workcell/runtime/statistics.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::remote {

// The topics of one run: `session` keeps concurrent runs on one DDS domain apart.
struct FeedbackTopics {
  std::string status, counters, results;
};
FeedbackTopics feedback_topics(const std::string& session);

struct FeedbackHostOptions {
  std::uint32_t dds_domain = 0;
  std::string session;
  std::optional<int> fifo_priority;  // for the host's thread, where permitted
  std::vector<int> cpus;
  // How long to wait for the link thread's counters to appear, and, once they have, for the next.
  std::chrono::milliseconds join_timeout{10'000};
};

struct FeedbackHostReport {
  std::uint64_t releases = 0;
  std::uint64_t status_waits = 0;  // releases whose cycle status arrived after the counters
  std::uint64_t stale_status = 0;  // releases run with an older status: none came within a period
  runtime::SeriesSnapshot execution;
  std::vector<std::string> not_applied;  // scheduling this machine did not allow
  std::string end;                       // why the host stopped
};

// Runs until the link thread's counters writer goes away, `stop` is set, or nothing arrives within
// join_timeout. Throws config::Error when the scenario has no feedback loop.
FeedbackHostReport run_feedback_host(const sim::Scenario& scenario, const FeedbackHostOptions& options,
                                     const std::atomic<bool>* stop = nullptr);

}  // namespace workcell::remote
