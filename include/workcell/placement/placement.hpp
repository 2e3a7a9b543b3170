#pragma once
// Where the controller's tasks run: the 3L configurer's file of the thesis (fig. 3.13) as TOML
// (docs/runtime.md, "The placement file"). It declares processes, their threads (scheduling: SCHED_FIFO
// priority, CPUs) and which task runs on which thread; moving a task is an edit of this file. The
// thread that runs the cycle task holds the robot and sensor links and is released by the robot's
// states; a task on another thread or in another process (vision, feedback) talks to it over
// Cyclone DDS.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "workcell/control/controller.hpp"

namespace workcell::placement {

struct ThreadPlacement {
  std::string name;
  std::vector<std::string> tasks;    // task names (control::Task::name())
  std::optional<double> period;      // s; when given, it must be the period of its tasks
  std::optional<int> fifo_priority;  // SCHED_FIFO 1..99 where permitted
  std::vector<int> cpus;             // affinity; empty: any
  int line = 0;                      // of its tasks in the file (0: the default placement)
  int period_line = 0;               // of its period_ms
};

struct ProcessPlacement {
  std::string name;
  int line = 0;
  std::vector<ThreadPlacement> threads;
};

struct Placement {
  std::string source;  // the file, for messages; "" for the default
  std::vector<ProcessPlacement> processes;
  std::uint32_t dds_domain = 0;  // the DDS domain its processes meet on (loopback only, docs/dds.md)
};

// One process, one thread, every task on it: what `workcell run` does without --placement.
Placement single_thread();
// Throws config::Error naming the file, line and key of every problem.
Placement load(const std::filesystem::path& file);
Placement parse(std::string_view text, std::string source_name);

// Where each task of one controller runs. The link site is the cycle task's process and thread.
struct Site {
  std::size_t process = 0, thread = 0;
  bool operator==(const Site&) const = default;
};
struct Layout {
  Site vision, cycle;
  std::optional<Site> feedback;  // when the controller has the feedback loop
  // A task runs away from the link thread (another thread or process): over DDS.
  bool vision_elsewhere() const { return !(vision == cycle); }
  bool feedback_elsewhere() const { return feedback && !(*feedback == cycle); }
};

// Checks the placement against a controller: every task it has placed exactly once, each thread's
// period that of its tasks, the tasks away from the link thread on a thread each. Tasks the
// controller does not have (feedback without the loop) are skipped. Throws config::Error keyed by
// the placement file's keys.
Layout resolve(const Placement& placement, const control::ControllerConfig& controller);

// The process of that name; throws std::invalid_argument listing the names when there is none.
std::size_t process_index(const Placement& placement, const std::string& name);

}  // namespace workcell::placement
