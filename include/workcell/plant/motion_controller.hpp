#pragma once
// The robot's own motion controller as the thesis measures it on the PUMA 560 (2.3, 4.2, fig. 4.1):
// an increment received at the sample instant k·τs extends the commanded path to p[k]; the segment
// from p[k-1] to p[k] is a cubic Q_k that needs p[k+1] (for its end tangent) and Q_{k-1} (for its
// start tangent), and it is executed over [k·τs + τd, k·τs + τd + τs]. So the robot reaches p[k]
// τa = τd + τs after the command, as measured (28.8 + 67.3 = 96.1 ms). The tool's rotation about
// the base z is interpolated by the same cubics, so it lags as the position does.
#include <cstdint>
#include <deque>

#include "workcell/geometry/units.hpp"
#include "workcell/geometry/vector.hpp"
#include "workcell/plant/arm.hpp"
#include "workcell/plant/ports.hpp"

namespace workcell::plant {

struct MotionControllerConfig {
  double sample_period = 0.0288;      // τs, s
  double preparatory_delay = 0.0673;  // τd, s; at least τs (the cubic needs p[k+1])
  double quantum = 1e-5;              // m per ALTER count
  double max_speed = 1.0;             // m/s; a larger increment is refused
  // The rotation's count and the wrist's largest angular speed, which the thesis does not give
  // (docs/errata.md item 18): 0.001 deg, and 180 deg/s (5.2 deg a sample); faster is refused.
  double rotation_quantum = 0.001 * units::deg;  // rad per count
  double max_rotation_speed = 180 * units::deg;  // rad/s
  // The robot moves (1 + this) times each increment: the 0.2 % discrepancy the thesis measured
  // between VAL's positions and its own acquisition (4.4.3.2 (a)). It accumulates with distance.
  double scale_error = 0.0;
};

class MotionController {
 public:
  MotionController(const MotionControllerConfig& config, const Vec3& start);

  // Opens sample k (k = 0, 1, ... at times k·τs) with a zero increment.
  void begin_sample(std::int64_t k);
  // Sets the increment of the open sample. Refuses (and holds) an increment over the speed limit
  // or a rotation over the wrist's.
  AlterReply alter(const AlterCounts& counts);
  // The interpolated tool setpoint at time t (its rotation from the start's). Only the segments
  // around "now" are kept: t must lie within the newest sample period (the history is bounded for
  // long real-time runs).
  ToolPose setpoint(double t) const;
  // The commanded path point p[k] of the open sample.
  const ToolPose& commanded() const { return points_.back(); }
  const MotionControllerConfig& config() const { return config_; }
  double total_delay() const { return config_.preparatory_delay + config_.sample_period; }
  double max_increment() const { return config_.max_speed * config_.sample_period; }
  double max_rotation_increment() const { return config_.max_rotation_speed * config_.sample_period; }

 private:
  const ToolPose& point(std::int64_t k) const;  // p[k]; before the first kept point, the last one dropped
  MotionControllerConfig config_;
  ToolPose start_;
  ToolPose before_first_;        // p[first_ - 1]: the start, or the newest point dropped from the history
  std::deque<ToolPose> points_;  // p[first_ .. first_ + size - 1]
  std::int64_t first_ = 0;
  std::int64_t open_ = -1;  // index of the open sample
};

}  // namespace workcell::plant
