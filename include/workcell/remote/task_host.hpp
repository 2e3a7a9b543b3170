#pragma once
// What the hosts of a task away from the robot link have in common (feedback_host.hpp,
// vision_host.hpp): the run's DDS topics, the options of the thread that hosts the task, and what
// it reports. A host runs in a process of its own (`workcell run --placement FILE --process NAME`,
// started by the link process) or on a thread of the link process, and is released by the samples
// the link thread publishes for its task.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "workcell/runtime/statistics.hpp"

namespace workcell::remote {

// The topics of one run: `session` keeps concurrent runs on one DDS domain apart.
struct SessionTopics {
  std::string status, counters, results;  // the feedback task's: cycle status and counters in, results out
  std::string camera, vision;             // the vision task's: camera samples in, its progress out
};
SessionTopics session_topics(const std::string& session);

struct HostOptions {
  std::uint32_t dds_domain = 0;
  std::string session;
  std::optional<int> fifo_priority;  // for the host's thread, where permitted
  std::vector<int> cpus;
  // How long to wait for the link thread's samples to appear, and, once they have, for the next.
  std::chrono::milliseconds join_timeout{10'000};
};

struct HostReport {
  std::uint64_t releases = 0;
  runtime::SeriesSnapshot execution;
  std::vector<std::string> not_applied;  // scheduling this machine did not allow
  std::string end;                       // why the host stopped
};

}  // namespace workcell::remote
