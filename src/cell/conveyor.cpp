#include "workcell/cell/conveyor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace workcell::cell {

Conveyor::Conveyor(const ConveyorConfig& config) : config_(config), noise_(config.seed) { speed_ = profile_speed(0.0); }

double Conveyor::profile_speed(double t) const {
  double v = config_.nominal_speed;
  switch (config_.profile) {
    case ConveyorConfig::Profile::constant: break;
    case ConveyorConfig::Profile::steps:
      for (const auto& s : config_.steps)
        if (t >= s.time) v = s.speed;
      break;
    case ConveyorConfig::Profile::stop_restart:
      if (t >= config_.stop_time && t < config_.restart_time) v = 0.0;
      break;
  }
  return v;
}

void Conveyor::advance(double t_next) {
  const double dt = t_next - time_;
  if (!(dt > 0.0)) return;
  // Regulation error: an Ornstein–Uhlenbeck process, discretised exactly for the step.
  if (config_.regulation_error > 0.0) {
    const double a = std::exp(-dt / config_.regulation_time_constant);
    regulation_ = a * regulation_ + config_.regulation_error * std::sqrt(1.0 - a * a) * noise_();
  }
  const double base = profile_speed(t_next);
  double target = base * (1.0 + regulation_);
  if (base != 0.0 && config_.ripple_amplitude > 0.0)
    target += config_.ripple_amplitude * std::sin(2.0 * std::numbers::pi * t_next / config_.ripple_period);
  // The ripple and the regulation error do not turn the belt round: only the profile does.
  target = base < 0.0 ? std::min(target, 0.0) : std::max(target, 0.0);
  const double dv_max = config_.max_acceleration * dt;
  const double v_next = speed_ + std::clamp(target - speed_, -dv_max, dv_max);
  position_ += 0.5 * (speed_ + v_next) * dt;
  speed_ = v_next;
  time_ = t_next;
}

std::int64_t BeltEncoder::counts(double belt_position) const {
  return static_cast<std::int64_t>(std::floor(belt_position / true_resolution_));
}

}  // namespace workcell::cell
