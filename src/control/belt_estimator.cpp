#include "workcell/control/belt_estimator.hpp"

namespace workcell::control {

BeltEstimate BeltEstimator::update(std::int64_t counts, double resolution, double time) {
  latest_ = config_.method == BeltEstimatorConfig::Method::kalman ? kalman(counts, resolution, time)
                                                                  : window(counts, resolution, time);
  return latest_;
}

BeltEstimate BeltEstimator::window(std::int64_t counts, double resolution, double time) {
  const std::size_t capacity = static_cast<std::size_t>(config_.window) + 1;
  if (size_ < capacity) {
    history_[(start_ + size_++) % capacity] = {counts, time};
  } else {
    history_[start_] = {counts, time};
    start_ = (start_ + 1) % capacity;
  }
  if (size_ < 2) return {};
  const Reading& oldest = history_[start_];
  const Reading& newest = history_[(start_ + size_ - 1) % capacity];
  const double elapsed = newest.time - oldest.time;
  if (!(elapsed > 0.0)) return {};
  return {static_cast<double>(newest.counts - oldest.counts) * resolution / elapsed, 0.0};
}

BeltEstimate BeltEstimator::kalman(std::int64_t counts, double resolution, double time) {
  const double z = static_cast<double>(counts) * resolution;
  const double r = resolution * resolution / 12 + config_.count_noise * config_.count_noise;
  if (!started_) {
    // The first reading fixes the position; the speed is not known yet (1 m/s, 1σ, covers any belt).
    started_ = true;
    position_ = z;
    speed_ = 0.0;
    p00_ = r;
    p01_ = 0.0;
    p11_ = 1.0;
    time_ = time;
    return {};
  }
  const double dt = time - time_;
  if (!(dt > 0.0)) return latest_;
  time_ = time;
  // Predict: constant speed over dt, the speed a random walk of intensity q (m²/s³).
  const double q = config_.speed_noise * config_.speed_noise;
  position_ += speed_ * dt;
  p00_ += dt * (2 * p01_ + dt * p11_) + q * dt * dt * dt / 3;
  p01_ += dt * p11_ + q * dt * dt / 2;
  p11_ += q * dt;
  // Correct with the reading.
  const double innovation = z - position_;
  const double s = p00_ + r;
  const double k0 = p00_ / s, k1 = p01_ / s;
  position_ += k0 * innovation;
  speed_ += k1 * innovation;
  // (I − K·H)·P: two states, well conditioned, so the short form keeps P symmetric and positive.
  const double n00 = (1 - k0) * p00_, n01 = (1 - k0) * p01_, n11 = p11_ - k1 * p01_;
  p00_ = n00;
  p01_ = n01;
  p11_ = n11;
  return {speed_, innovation};
}

}  // namespace workcell::control
