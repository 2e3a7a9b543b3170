#include "workcell/cell/drift.hpp"

#include <algorithm>
#include <cmath>

namespace workcell::cell {

bool PartDriftConfig::any() const {
  return step != Vec3::Zero() || step_rotation != 0.0 ||
         (rate_end > rate_start && (rate != Vec3::Zero() || rotation_rate != 0.0)) || vibration > 0.0 ||
         vibration_rotation > 0.0;
}

DriftOffset PartDrift::advance(double t) {
  const auto& c = config_;
  if ((c.vibration > 0.0 || c.vibration_rotation > 0.0) && t > time_) {
    // Discretised exactly for the step, as the belt's regulation error (conveyor.cpp).
    const double a = std::exp(-(t - time_) / c.vibration_time_constant);
    const double b = std::sqrt(1.0 - a * a);
    const Vec3 sigma(c.vibration, c.vibration, c.vibration_rotation);
    for (int i = 0; i < 3; ++i) vibration_[i] = a * vibration_[i] + sigma[i] * b * noise_();
  }
  time_ = std::max(time_, t);
  DriftOffset d;
  if (t >= c.step_time) {
    d.translation += c.step;
    d.rotation += c.step_rotation;
  }
  const double drifting = std::clamp(t, c.rate_start, std::max(c.rate_start, c.rate_end)) - c.rate_start;
  d.translation += c.rate * drifting + Vec3(vibration_.x(), vibration_.y(), 0.0);
  d.rotation += c.rotation_rate * drifting + vibration_.z();
  d.translation.z() = 0.0;
  return d;
}

}  // namespace workcell::cell
