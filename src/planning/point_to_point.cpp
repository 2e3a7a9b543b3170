#include "workcell/planning/point_to_point.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace workcell::planning {

Vec3 PointToPoint::step(const Vec3& command, const Vec3& goal) {
  const Vec3 d = goal - command;
  const double dist = d.norm();
  if (arrived_ || dist == 0.0) {
    arrived_ = true;
    velocity_.setZero();
    return d;
  }
  // Fastest speed from which the robot can still stop at the goal.
  const double v_allowed = std::min(limits_.speed, std::sqrt(2.0 * limits_.acceleration * dist));
  const Vec3 wanted = d / dist * v_allowed;
  Vec3 dv = wanted - velocity_;
  const double dv_max = limits_.acceleration * period_;
  if (dv.norm() > dv_max) dv *= dv_max / dv.norm();
  velocity_ += dv;
  const Vec3 r = velocity_ * period_;
  if (r.norm() >= dist || dist < 1e-7) {
    arrived_ = true;
    velocity_.setZero();
    return d;
  }
  return r;
}

namespace {

struct Excess {
  JointLimitExcess excess;
  double time;  // s into the move
};

// The move stepped as the return task steps it, every sample's point, velocity and acceleration
// checked; the first excess, or none.
std::optional<Excess> first_excess(const MoveLimits& limits, double period, const Vec3& from, const Vec3& velocity,
                                   const Vec3& goal, const JointLimitCheck& check) {
  PointToPoint move(limits, period);
  move.start(velocity);
  Vec3 command = from;
  Vec3 last_velocity = velocity;
  for (int k = 1; !move.arrived(); ++k) {
    const Vec3 increment = move.step(command, goal);
    command += increment;
    const Vec3 v = move.arrived() ? Vec3::Zero() : Vec3(increment / period);
    if (const auto excess = check.check(command, v, (v - last_velocity) / period)) return Excess{*excess, k * period};
    last_velocity = v;
  }
  return std::nullopt;
}

}  // namespace

FittedMove fit_to_joint_limits(const MoveLimits& limits, double sample_period, const Vec3& from, const Vec3& velocity,
                               const Vec3& goal, const JointLimitCheck& check) {
  auto scaled = [&](double s) { return MoveLimits{limits.speed * s, limits.acceleration * s * s}; };
  auto fails = [&](double s) { return first_excess(scaled(s), sample_period, from, velocity, goal, check); };
  FittedMove fit;
  fit.limits = limits;
  const auto full = fails(1.0);
  if (!full) return fit;
  fit.at_full_scale = full->excess;
  fit.at_full_scale_time = full->time;
  double lo = FittedMove::kSlowestScale, hi = 1.0;  // lo passes, hi fails
  if (fails(lo)) {
    fit.feasible = false;
    hi = lo;
  } else {
    while (hi - lo > 0.01) {
      const double mid = (lo + hi) / 2;
      (fails(mid) ? hi : lo) = mid;
    }
  }
  fit.scale = lo;
  fit.limits = scaled(lo);
  return fit;
}

std::string describe(const FittedMove& fit, std::string_view move) {
  if (!fit.at_full_scale) return "";
  const std::string full =
      fmt::format("at its full speed ({:.0f} mm/s) it reaches {} {:.2f} s into the move",
                  fit.limits.speed / fit.scale * 1e3, describe(*fit.at_full_scale), fit.at_full_scale_time);
  if (!fit.feasible)
    return fmt::format("{} exceeds the arm's joint limits even at {:.0f} % of its speed: {}", move, 100 * fit.scale,
                       full);
  return fmt::format("{} ran at {:.0f} % of its speed limits ({:.0f} mm/s): {}", move, 100 * fit.scale,
                     fit.limits.speed * 1e3, full);
}

}  // namespace workcell::planning
