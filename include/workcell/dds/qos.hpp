#pragma once
// The DDS quality of service of a channel, the same at both ends, and the choice for each channel
// that crosses processes (docs/dds.md gives the reasons).
#include <chrono>

namespace workcell::dds {

enum class Reliability {
  best_effort,  // a lost sample stays lost; the writer keeps nothing for retransmission
  reliable,     // lost samples are resent from the writer's history until acknowledged
};

struct ChannelQos {
  static constexpr int kKeepAll = 0;

  Reliability reliability = Reliability::reliable;
  // Keep-last depth of the writer's history (what it can resend) and of the reader's (what waits
  // for read_next); kKeepAll: every sample until taken. A keep-all writer blocks for up to one
  // period when readers fall that far behind, so keep-all is not for the periodic path.
  int history_depth = 1;
  // Transient-local durability: a reader that matches later gets the writer's history. Otherwise
  // volatile: it gets what is written after it matched.
  bool late_joiners_get_history = false;
  // The writer task's period: the deadline (a reader counts each period without a new sample) and
  // the unit of the liveliness lease. Zero: no deadline, an infinite lease.
  std::chrono::nanoseconds period{0};
  // Automatic liveliness: the writer's participant asserts it; a reader counts the writer lost when
  // nothing from it arrived for lease_periods × period.
  int lease_periods = 3;
};

// control::FeedbackSample, the feedback task's result u[k]: reliable, keep-last 8, transient-local.
ChannelQos feedback_qos(std::chrono::nanoseconds period);
// control::CounterSample, the joint counters for a feedback task elsewhere: reliable, keep-last 8,
// volatile.
ChannelQos counters_qos(std::chrono::nanoseconds period);
// control::CameraSample, the camera port for a vision task elsewhere, every sensor state: reliable,
// keep-last 64, volatile.
ChannelQos camera_qos(std::chrono::nanoseconds period);
// control::VisionProgress, the vision task's answer to each camera sample: reliable, keep-last 8,
// volatile.
ChannelQos vision_qos(std::chrono::nanoseconds period);
// control::CycleStatus, published every sample: best-effort, keep-last 1, volatile.
ChannelQos status_qos(std::chrono::nanoseconds period);

}  // namespace workcell::dds
