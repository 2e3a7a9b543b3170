#include "workcell/planning/jerk_limited.hpp"

#include <algorithm>
#include <cmath>

#include "workcell/planning/minimum_time.hpp"

namespace workcell::planning {

namespace {

using Segment = JerkProfile::Segment;

AxisState advance(AxisState s, double jerk, double t) {
  s.position += t * (s.velocity + t * (s.acceleration / 2 + t * jerk / 6));
  s.velocity += t * (s.acceleration + t * jerk / 2);
  s.acceleration += t * jerk;
  return s;
}

// The time-optimal change from (v0, a0) to (v1, 0) with |a0| ≤ A: jerk ±J to a peak acceleration
// (held at A when it would exceed it), then ∓J back to 0. Ramping a0 straight to 0 changes the
// velocity by a0·|a0|/2J: a v1 above that needs a push up first, one below a push down.
void change_velocity(double v0, double a0, double v1, double max_a, double max_j, Segment* out) {
  const double sign = v1 >= v0 + a0 * std::abs(a0) / (2 * max_j) ? 1.0 : -1.0;
  const double a = sign * a0, dv = sign * (v1 - v0);
  // Up from a to the peak and down to 0 gains (2·peak² − a²)/2J.
  double peak = std::sqrt(std::max(0.0, max_j * dv + a * a / 2));
  double hold = 0.0;
  if (peak > max_a) {
    peak = max_a;
    hold = std::max(0.0, (dv - (2 * max_a * max_a - a * a) / (2 * max_j)) / max_a);
  }
  out[0] = {sign * max_j, std::max(0.0, peak - a) / max_j};
  out[1] = {0.0, hold};
  out[2] = {-sign * max_j, peak / max_j};
}

// To rest through the peak velocity vp: change to vp (departure bounds), cruise, change to 0
// (arrival bounds).
JerkProfile through(const AxisState& s, double vp, double cruise, const AxisLimits& l) {
  JerkProfile p;
  change_velocity(s.velocity, s.acceleration, vp, l.acceleration, l.jerk, &p.segments[0]);
  p.segments[3] = {0.0, cruise};
  change_velocity(vp, 0.0, 0.0, l.arrival_acceleration, l.arrival_jerk, &p.segments[4]);
  return p;
}

// The time to the peak velocity: the first three segments.
double to_peak(const JerkProfile& p) {
  return p.segments[0].duration + p.segments[1].duration + p.segments[2].duration;
}

double end_position(const JerkProfile& p, AxisState s) {
  for (const auto& seg : p.segments) s = advance(s, seg.jerk, seg.duration);
  return s.position;
}

// The landing tolerance: an axis this close to the target's state is put on it. Each sample the
// target is estimated afresh, and on the thesis cell its position moves by a few tenths of a
// millimetre and its speed by about 1 mm/s (0.1 mm encoder counts, speed over 4 samples): a plan
// cannot settle that within a sample, and time-optimal re-planning would chase it bang-bang. The
// jump a landing makes is of the size MT's synchronisation makes from the same noise. With
// |a| ≤ J·τs it cannot cut short a plan's last segment (there |a| = J·T, T the time left).
constexpr double kLandPosition = 0.25e-3, kLandVelocity = 5e-3;  // m, m/s

}  // namespace

double JerkProfile::duration() const {
  double t = 0.0;
  for (const auto& seg : segments) t += seg.duration;
  return t;
}

AxisState JerkProfile::at(const AxisState& start, double time) const {
  AxisState s = start;
  for (const auto& seg : segments) {
    const double dt = std::min(time, seg.duration);
    s = advance(s, seg.jerk, dt);
    time -= dt;
    if (time <= 0.0) return s;
  }
  return advance(s, 0.0, time);  // at rest (to rounding) after the profile
}

JerkProfile plan_to_rest(const AxisState& start, const AxisLimits& l) {
  // The end position rises with the peak velocity vp (Berscheid & Kröger's UDDU/UDUD profiles
  // without cruise): at the velocity bounds a cruise makes up what is left, between them the vp
  // whose profile ends exactly at 0 is found by false position (Illinois).
  double hi = l.max_velocity, lo = l.min_velocity;
  double f_hi = end_position(through(start, hi, 0.0, l), start);
  if (f_hi <= 0.0) return through(start, hi, -f_hi / hi, l);
  double f_lo = end_position(through(start, lo, 0.0, l), start);
  if (f_lo >= 0.0) return through(start, lo, -f_lo / lo, l);
  // vp = 0 first: it is the root all through the deceleration to rest, where the end position is
  // flat in vp and false position would leave the remaining time uncertain by tens of µs.
  constexpr double kPositionTolerance = 1e-13;  // m
  const double f_zero = end_position(through(start, 0.0, 0.0, l), start);
  if (std::abs(f_zero) <= kPositionTolerance) return through(start, 0.0, 0.0, l);
  (f_zero > 0.0 ? hi : lo) = 0.0;
  (f_zero > 0.0 ? f_hi : f_lo) = f_zero;
  int side = 0;
  double vp = 0.0;
  for (int i = 0; i < 100 && hi - lo > 1e-15; ++i) {
    vp = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double f = end_position(through(start, vp, 0.0, l), start);
    if (std::abs(f) <= kPositionTolerance) break;
    if (f > 0.0) {
      hi = vp, f_hi = f;
      if (side == 1) f_lo /= 2;
      side = 1;
    } else {
      lo = vp, f_lo = f;
      if (side == -1) f_hi /= 2;
      side = -1;
    }
  }
  return through(start, vp, 0.0, l);
}

void JerkLimitedModel::reset() {
  synchronising_ = false;
  arriving_ = {};
  checked_speed_.reset();
  plans_checked_ = 0;
  velocity_ = Vec3::Zero();
  acceleration_ = Vec3::Zero();
}

PathStep JerkLimitedModel::step(const PathInput& in) {
  const auto& t = config_.timing;
  PathStep out;
  if (synchronising_) {
    out.phase = Phase::synchronise;
    out.increment = MinimumTimeModel::synchronise(in, t);
    return out;
  }
  out.phase = Phase::intercept;
  const double vr = config_.robot_speed;
  if (!(std::abs(in.belt_speed) < vr)) {
    // A speed limit at or below the belt's: the part can never be matched.
    out.refusal = Refusal{Refusal::Code::belt_not_slower_than_robot, {vr, in.belt_speed}};
    return out;
  }
  // As MT (4.7): the part τd ahead, where the robot will be when this increment starts to act.
  const Vec3 target_velocity(in.belt_speed, 0.0, 0.0);
  const Vec3 target = in.part + target_velocity * t.preparatory_delay;
  std::array<AxisState, 3> rel;
  std::array<JerkProfile, 3> plan;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto axis = static_cast<int>(i);
    const double u = target_velocity[axis];
    rel[i] = {in.command[axis] - target[axis], velocity_[axis] - u, acceleration_[axis]};
    const double a_leave = arriving_[i] ? config_.acceleration : config_.departure_acceleration;
    const double j_leave = arriving_[i] ? config_.jerk : config_.departure_jerk;
    plan[i] = plan_to_rest(rel[i], {-vr - u, vr - u, a_leave, j_leave, config_.acceleration, config_.jerk});
    out.predicted_intercept_time = std::max(out.predicted_intercept_time, plan[i].duration());
  }
  // On a belt at constant speed each plan is what is left of the last one (Bellman), which was
  // checked; a new target speed makes a new plan.
  if (config_.joint_limits && (!checked_speed_ || std::abs(target_velocity.x() - *checked_speed_) > kLandVelocity)) {
    checked_speed_ = target_velocity.x();
    ++plans_checked_;
    if (const auto refusal = check_joints(rel, plan, target, target_velocity, out.predicted_intercept_time)) {
      out.refusal = refusal;
      return out;
    }
  }
  bool arrived = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto axis = static_cast<int>(i);
    const double u = target_velocity[axis];
    // Past the peak the state is on the arrival's bounds, and re-planning keeps it there.
    arriving_[i] = arriving_[i] || to_peak(plan[i]) <= t.sample_period;
    const bool close = std::abs(rel[i].position) <= kLandPosition && std::abs(rel[i].velocity) <= kLandVelocity &&
                       std::abs(rel[i].acceleration) <= config_.jerk * t.sample_period;
    const bool lands = plan[i].duration() <= t.sample_period || close;
    const AxisState next = lands ? AxisState{} : plan[i].at(rel[i], t.sample_period);
    arrived = arrived && lands;
    out.increment[axis] = next.position - rel[i].position + u * t.sample_period;
    velocity_[axis] = next.velocity + u;
    acceleration_[axis] = next.acceleration;
  }
  if (arrived) {
    // On the part with its velocity: from here on MT's synchronisation (4.12), which this sample's
    // increment already meets.
    out.increment = MinimumTimeModel::synchronise(in, t);
    out.interception_completed = true;
    synchronising_ = true;
  }
  return out;
}

std::optional<Refusal> JerkLimitedModel::check_joints(const std::array<AxisState, 3>& rel,
                                                      const std::array<JerkProfile, 3>& plan, const Vec3& target,
                                                      const Vec3& target_velocity, double duration) const {
  // The plan's state every τs, to its end; the excess found first is the one refused.
  const double tau = config_.timing.sample_period;
  for (double time = tau; time < duration + tau; time += tau) {
    Vec3 position, velocity, acceleration;
    for (std::size_t i = 0; i < 3; ++i) {
      const auto axis = static_cast<int>(i);
      const AxisState s = plan[i].at(rel[i], time);
      position[axis] = target[axis] + target_velocity[axis] * time + s.position;
      velocity[axis] = target_velocity[axis] + s.velocity;
      acceleration[axis] = s.acceleration;
    }
    const auto excess = config_.joint_limits->check(position, velocity, acceleration);
    if (!excess) continue;
    if (excess->kind == JointLimitExcess::Kind::unreachable)
      return Refusal{Refusal::Code::unreachable, {position.x(), position.y(), position.z(), time}};
    return Refusal{Refusal::Code::joint_limit,
                   {excess->joint + 1.0, excess->kind == JointLimitExcess::Kind::torque ? 1.0 : 0.0, excess->value,
                    excess->limit, time}};
  }
  return std::nullopt;
}

std::vector<std::pair<std::string, double>> JerkLimitedModel::parameters() const {
  return {{"robot_speed_mm_s", config_.robot_speed * 1e3},
          {"acceleration_mm_s2", config_.acceleration * 1e3},
          {"jerk_mm_s3", config_.jerk * 1e3},
          {"departure_acceleration_mm_s2", config_.departure_acceleration * 1e3},
          {"departure_jerk_mm_s3", config_.departure_jerk * 1e3},
          {"sample_period_ms", config_.timing.sample_period * 1e3},
          {"preparatory_delay_ms", config_.timing.preparatory_delay * 1e3},
          {"total_delay_ms", config_.timing.total_delay * 1e3}};
}

}  // namespace workcell::planning
