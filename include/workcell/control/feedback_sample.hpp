#pragma once
// What the feedback task reads and publishes, as values that can cross threads and processes.
#include <array>
#include <cstdint>

#include "workcell/geometry/vector.hpp"

namespace workcell::control {

// What the feedback task publishes when a measurement's result is ready.
struct FeedbackSample {
  double measured_at = 0.0;  // s, when the counters were read
  double error = 0.0;        // e_x = p_w − x_act, m
  double output = 0.0;       // u[k], m: the position offset the path task should hold
  Vec3 actual = Vec3::Zero();
  bool active = false;  // the loop is closed (synchronising)
};

// The joint counters read at a release of the feedback task, for a feedback task that runs away
// from the encoder board (another thread or process): the board as the path task's thread saw it.
struct CounterSample {
  std::int64_t release = 0;  // the feedback task's release index
  std::array<std::uint16_t, 6> registers{};
  std::array<double, 6> preset_angles{};  // rad, the board's (plant::JointEncoderBoard)
};

}  // namespace workcell::control
