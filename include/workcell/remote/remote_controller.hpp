#pragma once
// The controller of a scenario against a cell behind the links (`workcell run --cell`): its tasks
// are released by what arrives — the vision task on every sensor state, the cycle task (and the
// feedback task at its period) on every robot state, whose command goes back at once. It records
// the same trace and summary as simulate (from the emulator's truth, when it sends it) and aborts
// safely when the link is lost.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "workcell/link/sequence.hpp"
#include "workcell/link/udp.hpp"
#include "workcell/runtime/statistics.hpp"
#include "workcell/sim/simulation.hpp"

namespace workcell::remote {

// Tasks on another thread or process (placement/): met over DDS (task_host.hpp).
struct TasksElsewhere {
  std::uint32_t dds_domain = 0;
  std::string session;
  bool vision = false, feedback = false;
  std::chrono::milliseconds join_timeout{10'000};  // for their endpoints to match, before the cell is called
};

struct RemoteOptions {
  link::LoopbackAddress cell;
  std::chrono::milliseconds connect_timeout{10'000};
  // Robot periods without a state that make the link lost, but never less than link_loss_min: a host
  // without a real-time kernel stalls for tens of milliseconds now and then, and the robot holds on
  // its own after its command timeout anyway.
  std::uint16_t link_loss_periods = 4;
  std::chrono::milliseconds link_loss_min{100};
  // Testing the cell's guard: this many bad packets in all, sent beside the commands (replayed,
  // reordered, corrupted, truncated, of another version); the cell must drop every one.
  std::uint32_t chaos_packets = 0;
  std::optional<TasksElsewhere> elsewhere;
  // The link thread's (the calling thread's) scheduling, where permitted. Applied after the DDS
  // entities exist, so that Cyclone's own threads keep the ordinary scheduling and never take
  // the link thread's CPU at its priority.
  std::optional<int> fifo_priority;
  std::vector<int> cpus;
};

// How the results of a feedback task elsewhere came back.
struct FeedbackLink {
  std::uint64_t counters_sent = 0, results = 0;
  // Results not in within half a robot period of the counters they answer: the path task used an older
  // one (and the record shows it).
  std::uint64_t late_results = 0;
};

// How the vision task elsewhere kept up with the camera samples.
struct VisionLink {
  std::uint64_t samples_sent = 0;
  // Answers the link thread waited for while a part was being imaged or analysed (so the cycle
  // task sees what simulate's would), and those not in within a quarter of a robot period: the
  // cycle task went on with the report before.
  std::uint64_t awaited = 0, late = 0;
};

struct RemoteRun {
  sim::RunResult run;
  link::LinkCounters counters;  // of every datagram from the cell
  std::uint64_t states = 0, commands = 0;
  std::uint32_t chaos_packets = 0;           // bad packets sent to test the cell
  std::uint64_t resent_commands = 0;         // commands the robot missed, their counts sent again
  runtime::SeriesSnapshot state_to_command;  // per robot state: its arrival to the command on the wire
  std::optional<std::string> link_lost;      // why the run ended early
  std::optional<FeedbackLink> feedback;      // when the feedback task ran elsewhere
  std::optional<VisionLink> vision;          // when the vision task ran elsewhere
  std::vector<std::string> not_applied;      // scheduling this machine did not allow
};

// Throws std::runtime_error when the cell does not answer within connect_timeout.
RemoteRun run_against_cell(const sim::Scenario& scenario, const RemoteOptions& options);

}  // namespace workcell::remote
