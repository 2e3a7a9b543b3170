#pragma once
// A part's drift relative to the belt (appendix I.1, item 5: vibration and disturbances): a
// translation and a rotation about its centroid, made of a step, a slow drift at a constant rate
// between two times, and a random vibration (an Ornstein–Uhlenbeck process, seeded). All off by
// default: the part then stays where the belt puts it.
#include <cstdint>

#include "workcell/cell/random.hpp"
#include "workcell/geometry/vector.hpp"

namespace workcell::cell {

struct PartDriftConfig {
  double step_time = 0.0;                   // s
  Vec3 step = Vec3::Zero();                 // m (x, y; z unused) from step_time on
  double step_rotation = 0.0;               // rad
  double rate_start = 0.0, rate_end = 0.0;  // s, the slow drift's interval
  Vec3 rate = Vec3::Zero();                 // m/s
  double rotation_rate = 0.0;               // rad/s
  double vibration = 0.0;                   // m, 1σ of each axis
  double vibration_rotation = 0.0;          // rad, 1σ
  double vibration_time_constant = 0.5;     // s
  std::uint64_t seed = 1;
  bool any() const;
};

// The drift at a time: where the part's centroid is, and how it is turned, relative to where the
// belt alone would have it.
struct DriftOffset {
  Vec3 translation = Vec3::Zero();  // m, cell frame (z is 0)
  double rotation = 0.0;            // rad, counter-clockwise
};

class PartDrift {
 public:
  explicit PartDrift(const PartDriftConfig& config) : config_(config), noise_(config.seed) {}
  // Moves the vibration on to t (times only increase) and returns the drift then.
  DriftOffset advance(double t);
  const PartDriftConfig& config() const { return config_; }

 private:
  PartDriftConfig config_;
  Normal noise_;
  double time_ = 0.0;
  Vec3 vibration_ = Vec3::Zero();  // x, y (m) and the rotation (rad) in z
};

}  // namespace workcell::cell
