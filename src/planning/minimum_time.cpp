#include "workcell/planning/minimum_time.hpp"

#include <cmath>

namespace workcell::planning {

InterceptSolution solve_intercept(const Vec3& c, double belt_speed, double robot_speed) {
  InterceptSolution out;
  const double vc = belt_speed, vr = robot_speed;
  const double c1 = c.x(), cc = c.squaredNorm();
  out.speed_ratio = vc > 0.0 ? vr / vc : std::numeric_limits<double>::infinity();
  if (cc == 0.0) {
    out.time = 0.0;
    return out;
  }
  // (V_r² − v_c²)·T² − 2·C1·v_c·T − |C|² = 0 (from 4.5 with |v_r| = V_r). With a = V_r² − v_c²
  // the positive root is T = |C|² / (√(C1²v_c² + a|C|²) − C1·v_c): the same root as (4.8) but
  // well conditioned, and still defined at V_r = v_c where (4.8) divides by zero.
  const double a = vr * vr - vc * vc;
  const double disc = c1 * c1 * vc * vc + a * cc;
  const double f = c1 != 0.0 ? cc / (c1 * c1) : std::numeric_limits<double>::infinity();
  const double r = out.speed_ratio;
  out.g = std::isfinite(f) && std::isfinite(r) ? 1.0 + (r * r - 1.0) * f : (a >= 0.0 ? 1.0 : -1.0);
  if (disc < 0.0) {
    out.refusal = Refusal{Refusal::Code::robot_slower_than_belt, {vr, vc, r, out.g, f}};
    return out;
  }
  const double denom = std::sqrt(disc) - c1 * vc;
  if (!(denom > 0.0)) {
    out.refusal = Refusal{Refusal::Code::cannot_catch_up, {c1, vr, vc}};
    return out;
  }
  out.time = cc / denom;
  return out;
}

Vec3 MinimumTimeModel::synchronise(const PathInput& in, const ControllerTiming& timing) {
  // (4.12): command the position the part will have when the robot gets there, τa from now;
  // y and z hold the part's (they are already there after interception).
  const Vec3 target = in.part + Vec3(in.belt_speed * timing.total_delay, 0.0, 0.0);
  return target - in.command;
}

PathStep MinimumTimeModel::step(const PathInput& in) {
  const auto& t = config_.timing;
  PathStep out;
  if (synchronising_) {
    out.phase = Phase::synchronise;
    out.increment = synchronise(in, t);
    return out;
  }
  // C[k] (4.7 with the sign of docs/errata.md item 1): the part's predicted position τd ahead,
  // where the robot will be when this increment starts to act, minus the robot's command.
  const Vec3 c = in.part + Vec3(in.belt_speed * t.preparatory_delay, 0.0, 0.0) - in.command;
  const auto sol = solve_intercept(c, in.belt_speed, config_.robot_speed);
  out.phase = Phase::intercept;
  if (!sol.time) {
    out.refusal = sol.refusal;
    return out;
  }
  out.predicted_intercept_time = *sol.time;
  const double m = *sol.time / t.sample_period;
  const Vec3 belt_step(in.belt_speed * t.sample_period, 0.0, 0.0);
  if (m > 1.0) {
    out.increment = c / m + belt_step;  // (4.6)
  } else {
    // Less than a sample left: (4.6) at m = 1 (the corrected 4.9) lands the command on the part's
    // position τa ahead, which is exactly where (4.12) keeps it from the next sample on.
    out.increment = c + belt_step;
    out.interception_completed = true;
    synchronising_ = true;
  }
  return out;
}

std::vector<std::pair<std::string, double>> MinimumTimeModel::parameters() const {
  return {{"robot_speed_mm_s", config_.robot_speed * 1e3},
          {"sample_period_ms", config_.timing.sample_period * 1e3},
          {"preparatory_delay_ms", config_.timing.preparatory_delay * 1e3},
          {"total_delay_ms", config_.timing.total_delay * 1e3}};
}

}  // namespace workcell::planning
