#pragma once
// The belt's speed v_c[k] from the encoder's counts and their times, as every path model needs it.
// `window`: the thesis's measure, the counts over the last N samples divided by their time (4.3);
// each reading's quantisation shows in it as noise of ±resolution/(N·τs). `kalman`: a Kalman filter
// on the position and the speed, each reading the true position quantised (variance resolution²/12
// plus the encoder's own noise). The speed is the drive's setpoint, a random walk (the controller
// does not know it), plus, when the drive's regulation is given, its regulation error: a first-order
// Gauss–Markov process of the drive's spec (1σ relative error, correlation time), the conveyor's own
// model (cell/conveyor.hpp). The filter averages the quantisation out while it follows the drive,
// and it exposes its innovation (the reading less its prediction) for the trace. A
// reading the random walk cannot explain (beyond kManoeuvreGate σ: the belt stopped, restarted or
// stepped) restarts the speed from the readings, as at the start, so the filter does not lag it.
// Every update is a few 3×3 products (some 150 flops), without allocation.
#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace workcell::control {

struct BeltEstimatorConfig {
  enum class Method { window, kalman };
  Method method = Method::window;
  int window = 1;  // samples (window)
  static constexpr int kMaxWindow = 100;
  // kalman: how fast the setpoint wanders, the random walk's intensity in m/s per √s, and the
  // encoder's noise beyond its quantisation (1σ, m). Without a regulation model, 3 mm/s per √s
  // stands in for a drive regulating to about 1 % with a 0.5 s correlation time.
  double speed_noise = 0.003;
  double count_noise = 0.0;
  // kalman: the drive's regulation error, 1σ relative to the speed (0.01 = 1 %; 0: none modelled),
  // and its correlation time (s).
  double regulation = 0.0;
  double regulation_time_constant = 0.5;
};

struct BeltEstimate {
  double speed = 0.0;       // m/s; 0 before two readings
  double innovation = 0.0;  // m, the last reading less its prediction (kalman; 0 for window)
  // The belt runs backwards: the speed is negative (window), and the reading fell (kalman, whose
  // speed settles around 0 on a stopped belt, either side of it).
  bool reversed = false;
};

class BeltEstimator {
 public:
  explicit BeltEstimator(const BeltEstimatorConfig& config) : config_(config) {}
  // A reading: `counts` of `resolution` m each at `time` s (times increase).
  BeltEstimate update(std::int64_t counts, double resolution, double time);
  const BeltEstimate& latest() const { return latest_; }
  // The belt's travel from a reading of `counts` to the latest update, m.
  double travel_since(std::int64_t counts, double resolution) const;

 private:
  BeltEstimate window(std::int64_t counts, double resolution, double time);
  BeltEstimate kalman(std::int64_t counts, double resolution, double time);

  BeltEstimatorConfig config_;
  BeltEstimate latest_;
  // window: the last window + 1 readings, oldest first from start_.
  struct Reading {
    std::int64_t counts = 0;
    double time = 0.0;
  };
  std::array<Reading, BeltEstimatorConfig::kMaxWindow + 1> history_{};
  std::size_t size_ = 0, start_ = 0;
  std::int64_t counts_ = 0;  // the latest reading
  // kalman: the state (position m, setpoint speed m/s, regulation error m/s), its covariance and
  // the last reading's time.
  static constexpr double kManoeuvreGate = 5.0;  // σ of the innovation
  bool started_ = false;
  Eigen::Vector3d state_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  double time_ = 0.0;
};

}  // namespace workcell::control
