#include "workcell/control/belt_estimator.hpp"

#include <cmath>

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
  return config_.method == BeltEstimatorConfig::Method::kalman ? state_[0] - static_cast<double>(counts) * resolution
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
    state_ = {z, 0.0, 0.0};
    covariance_ = Eigen::Vector3d(r, kSpeedPrior, 0.0).asDiagonal();
    time_ = time;
    return {};
  }
  const double dt = time - time_;
  if (!(dt > 0.0)) return latest_;
  time_ = time;
  const bool fell = counts < counts_;
  // Predict over dt: the setpoint constant but for a random walk of intensity q, the regulation
  // error decaying by φ = e^(−dt/T) toward 0 and driven to its variance σ² (σ relative to the
  // speed), the position their integral; Q the exact noise of that (integrated Gauss–Markov).
  const double q = config_.speed_noise * config_.speed_noise;
  const double tc = config_.regulation_time_constant;
  const double sigma = config_.regulation * std::abs(state_[1] + state_[2]);
  const double phi = config_.regulation > 0.0 ? std::exp(-dt / tc) : 1.0;
  const double decayed = config_.regulation > 0.0 ? tc * (1 - phi) : dt;  // ∫φ over dt
  Eigen::Matrix3d f;
  f << 1, dt, decayed, 0, 1, 0, 0, 0, phi;
  Eigen::Matrix3d noise;
  const double s2 = sigma * sigma;
  const double q_pp = q * dt * dt * dt / 3 + 2 * s2 * tc * (dt - 2 * decayed + tc * (1 - phi * phi) / 2);
  const double q_pe = s2 * tc * (1 - phi) * (1 - phi);
  noise << q_pp, q * dt * dt / 2, q_pe, q * dt * dt / 2, q * dt, 0, q_pe, 0, s2 * (1 - phi * phi);
  const Eigen::Matrix3d before = covariance_;
  covariance_ = f * before * f.transpose() + noise;
  state_ = f * state_;
  const double innovation = z - state_[0];
  if (innovation * innovation > kManoeuvreGate * kManoeuvreGate * (covariance_(0, 0) + r)) {
    // A change the model cannot explain: the speed known no better than at the start, and all of
    // it setpoint (the regulation error estimated before the change is not left to decay).
    state_[1] += state_[2];
    state_[2] = 0.0;
    Eigen::Matrix3d reset = Eigen::Matrix3d::Zero();
    reset(0, 0) = before(0, 0);
    reset(1, 1) = kSpeedPrior;
    covariance_ = f * reset * f.transpose() + noise;
  }
  // Correct with the reading (H = [1 0 0]).
  const double s = covariance_(0, 0) + r;
  const Eigen::Vector3d gain = covariance_.col(0) / s;
  state_ += gain * innovation;
  covariance_ -= gain * covariance_.row(0);
  covariance_ = (covariance_ + covariance_.transpose()) / 2;
  const double speed = state_[1] + state_[2];
  return {speed, innovation, speed < 0.0 && fell};
}

}  // namespace workcell::control
