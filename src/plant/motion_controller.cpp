#include "workcell/plant/motion_controller.hpp"

#include <cmath>

namespace workcell::plant {

MotionController::MotionController(const MotionControllerConfig& config, const Vec3& start)
    : config_(config), start_(start), before_first_(start) {}

void MotionController::begin_sample(std::int64_t k) {
  const Vec3 last = points_.empty() ? start_ : points_.back();
  if (points_.empty()) first_ = k;
  points_.push_back(last);
  open_ = k;
  // Segments older than the one executing now are no longer needed: keep a margin of samples
  // covering τd plus the two points behind the executing segment.
  const auto keep = static_cast<std::size_t>(std::ceil(config_.preparatory_delay / config_.sample_period)) + 4;
  while (points_.size() > keep) {
    before_first_ = points_.front();
    points_.pop_front();
    ++first_;
  }
}

AlterReply MotionController::alter(const AlterCounts& counts) {
  if (open_ < 0) return {AlterReply::Refusal::no_sample_open};
  const Vec3 r = Vec3(counts[0], counts[1], counts[2]) * config_.quantum;
  const double limit = config_.max_speed * config_.sample_period;
  if (r.norm() > limit) return {AlterReply::Refusal::over_speed_limit, r.norm(), limit};
  points_.back() = point(open_ - 1) + r * (1.0 + config_.scale_error);
  return {};
}

const Vec3& MotionController::point(std::int64_t k) const {
  if (points_.empty()) return start_;
  if (k < first_) return before_first_;
  const auto i = static_cast<std::size_t>(k - first_);
  return i < points_.size() ? points_[i] : points_.back();
}

Vec3 MotionController::setpoint(double t) const {
  const double s = (t - config_.preparatory_delay) / config_.sample_period;
  const auto k = static_cast<std::int64_t>(std::floor(s));
  if (k < 0 || points_.empty()) return start_;
  const double u = s - static_cast<double>(k);
  // Q_k runs from p[k-1] to p[k]; Catmull–Rom tangents make it C1 with Q_{k-1} and Q_{k+1}.
  const Vec3& p0 = point(k - 1);
  const Vec3& p1 = point(k);
  const Vec3 m0 = 0.5 * (p1 - point(k - 2));
  const Vec3 m1 = 0.5 * (point(k + 1) - p0);
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
}

}  // namespace workcell::plant
