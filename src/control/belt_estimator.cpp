#include "workcell/control/belt_estimator.hpp"

namespace workcell::control {

BeltEstimate BeltEstimator::update(std::int64_t counts, double resolution, double time) {
  latest_ = config_.method == BeltEstimatorConfig::Method::kalman ? kalman(counts, resolution, time)
                                                                  : window(counts, resolution, time);
  counts_ = counts;
  return latest_;
}

double BeltEstimator::travel_since(std::int64_t counts, double resolution) const {
  // The window's is the readings' difference, as the thesis has it; the filter's the filtered
  // position's, without the reading's quantisation.
  return config_.method == BeltEstimatorConfig::Method::kalman ? position_ - static_cast<double>(counts) * resolution
                                                               : static_cast<double>(counts_ - counts) * resolution;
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
  const double speed = static_cast<double>(newest.counts - oldest.counts) * resolution / elapsed;
  return {speed, 0.0, speed < 0.0};
}

BeltEstimate BeltEstimator::kalman(std::int64_t counts, double resolution, double time) {
  const double z = static_cast<double>(counts) * resolution;
  const double r = resolution * resolution / 12 + config_.count_noise * config_.count_noise;
  // The speed not known (1 m/s, 1σ, covers any belt): at the start and after a manoeuvre.
  constexpr double kSpeedPrior = 1.0;
  if (!started_) {
    // The first reading fixes the position.
    started_ = true;
    position_ = z;
    speed_ = 0.0;
    p00_ = r;
    p01_ = 0.0;
    p11_ = kSpeedPrior;
    time_ = time;
    return {};
  }
  const double dt = time - time_;
  if (!(dt > 0.0)) return latest_;
  time_ = time;
  const bool fell = counts < counts_;
  // Predict: constant speed over dt, the speed a random walk of intensity q (m²/s³).
  const double q = config_.speed_noise * config_.speed_noise;
  const auto predict = [&](double p00, double p01, double p11) {
    p00_ = p00 + dt * (2 * p01 + dt * p11) + q * dt * dt * dt / 3;
    p01_ = p01 + dt * p11 + q * dt * dt / 2;
    p11_ = p11 + q * dt;
  };
  const double p00 = p00_, p01 = p01_;
  predict(p00, p01, p11_);
  position_ += speed_ * dt;
  const double innovation = z - position_;
  if (innovation * innovation > kManoeuvreGate * kManoeuvreGate * (p00_ + r)) predict(p00, 0.0, kSpeedPrior);
  // Correct with the reading.
  const double s = p00_ + r;
  const double k0 = p00_ / s, k1 = p01_ / s;
  position_ += k0 * innovation;
  speed_ += k1 * innovation;
  // (I − K·H)·P: two states, well conditioned, so the short form keeps P symmetric and positive.
  const double n00 = (1 - k0) * p00_, n01 = (1 - k0) * p01_, n11 = p11_ - k1 * p01_;
  p00_ = n00;
  p01_ = n01;
  p11_ = n11;
  return {speed_, innovation, speed_ < 0.0 && fell};
}

}  // namespace workcell::control
