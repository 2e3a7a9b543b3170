#pragma once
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

}  // namespace workcell::control
