#pragma once
// The conveyor belt of the cell: its speed as the drive produces it (a profile, ripple and a seeded
// regulation error), the belt position it integrates, and the belt encoder that reports it.
#include <cstdint>
#include <limits>
#include <vector>

#include "workcell/cell/random.hpp"

namespace workcell::cell {

struct SpeedStep {
  double time;   // s, from the start of the run
  double speed;  // m/s, held from `time` on; negative: the belt runs backwards (upstream)
};

struct ConveyorConfig {
  enum class Profile { constant, steps, stop_restart };
  double nominal_speed = 0.1;  // m/s
  Profile profile = Profile::constant;
  std::vector<SpeedStep> steps;           // Profile::steps, sorted by time
  double stop_time = 0.0;                 // Profile::stop_restart: t_a of fig. 4.21
  double restart_time = 0.0;              // and t_b
  double ripple_amplitude = 0.0;          // m/s, sinusoidal ripple on the speed
  double ripple_period = 1.0;             // s
  double regulation_error = 0.0;          // 1-sigma relative speed error of the drive (0.01 = 1 %)
  double regulation_time_constant = 0.5;  // s, correlation time of that error
  double max_acceleration = std::numeric_limits<double>::infinity();  // m/s^2; inf: speed changes abruptly
  std::uint64_t seed = 1;
  double centreline_y = 0.0;  // m, cell-frame y of the belt's centreline
  double surface_z = 0.0;     // m, cell-frame z of the belt surface
};

class Conveyor {
 public:
  explicit Conveyor(const ConveyorConfig& config);
  // Advances the belt to time t_next (one fine step later).
  void advance(double t_next);
  double time() const { return time_; }
  double position() const { return position_; }  // m of belt travel since the start
  double speed() const { return speed_; }        // m/s, true belt speed now
  // The speed the profile asks for at time t (before regulation error and acceleration limit).
  double profile_speed(double t) const;

 private:
  ConveyorConfig config_;
  Normal noise_;
  double time_ = 0.0;
  double position_ = 0.0;
  double speed_ = 0.0;
  double regulation_ = 0.0;  // current relative regulation error
};

// Quadrature belt encoder: an integer count of belt travel. Belt position is read from it, never
// from integrating a speed (docs/architecture.md).
class BeltEncoder {
 public:
  // `true_resolution`: the belt travel one count really is (a worn wheel, belt stretch); by default
  // the nominal one.
  explicit BeltEncoder(double resolution, double true_resolution = 0.0)
      : resolution_(resolution), true_resolution_(true_resolution > 0.0 ? true_resolution : resolution) {}
  std::int64_t counts(double belt_position) const;
  double resolution() const { return resolution_; }  // m per count, nominal

 private:
  double resolution_;
  double true_resolution_;
};

}  // namespace workcell::cell
