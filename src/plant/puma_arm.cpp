#include "workcell/plant/puma_arm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "workcell/geometry/units.hpp"

namespace workcell::plant {

using robot::describe;
using robot::DynamicsOptions;
using robot::IkSolution;
using robot::IkSolutions;
using robot::Pose;

namespace {

// Tool z along -z of the base (pointing down), tool x along the base x (the conveyor).
Mat3 pointing_down() { return (Mat3() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished(); }

// The base z rotation of `now` from `start`: the yaw of now·startᵀ.
double yaw_from(const Mat3& start, const Mat3& now) {
  const Mat3 r = now * start.transpose();
  return std::atan2(r(1, 0), r(0, 0));
}

// Bit for bit: a -0 is not a 0 here, as an angle solved from it may differ.
template <class Vector>
bool same_bits(const Vector& a, const Vector& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

std::string mm(const Vec3& p) {
  return fmt::format("({:.1f}, {:.1f}, {:.1f}) mm", units::to_mm(p.x()), units::to_mm(p.y()), units::to_mm(p.z()));
}

// Both models must put the tool in about the same place for the same joints.
void check_same_arm(const Kinematics& arm, const Kinematics& controller) {
  constexpr double kTolerance = 0.1;  // m: tool offsets and millimetre-scale lengths may differ
  Joints bent;
  bent << 0.0, 0.25 * std::numbers::pi, std::numbers::pi, 0.0, 0.25 * std::numbers::pi, 0.0;  // Corke's qn
  for (const Joints& q : {Joints(Joints::Zero()), bent}) {
    const double gap = (arm.forward(q).position - controller.forward(q).position).norm();
    if (gap > kTolerance)
      throw std::invalid_argument(fmt::format(
          "robot models {} and {} place the tool {:.0f} mm apart at the same joints: they must describe the same arm "
          "in the same joint coordinates",
          arm.model().name, controller.model().name, units::to_mm(gap)));
  }
}

ConfigurationFilter only(const Configuration& c) {
  ConfigurationFilter f;
  f.right = c.right;
  f.up = c.up;
  f.flip = c.flip;
  return f;
}

DynamicsOptions plant_options(const ServoOptions& servo, bool with_payload) {
  DynamicsOptions o;
  o.coulomb_smoothing = servo.coulomb_smoothing;
  if (with_payload) o.payload = servo.payload;
  return o;
}

}  // namespace

// ---- PumaArm ----

PumaArm::PumaArm(RobotModel arm, RobotModel controller, ArmOptions options, std::string kind, bool has_torques)
    : arm_(arm),
      controller_(controller),
      options_(options),
      name_(fmt::format("{} ({})", arm.name, kind)),
      has_torques_(has_torques),
      tool_rotation_(pointing_down()),
      posture_(only(options.configuration)) {
  check_same_arm(arm_, controller_);
  if (controller.encoders) counters_.emplace(*controller.encoders);
}

std::optional<std::string> PumaArm::reset(const Vec3& tool_position) {
  fault_.reset();
  if (!all_finite(tool_position)) return "the start position is not finite";
  const Pose target{tool_rotation_, tool_position};
  const auto solution = controller_.nearest(target, q_, posture(), options_.singularity);
  if (!solution) {
    const IkSolutions all = controller_.inverse(target, options_.singularity);
    if (all.count == 0) return fmt::format("start position {}: {}", mm(tool_position), describe(all.failure));
    return fmt::format("start position {}: no '{}' posture pointing down within the joint limits", mm(tool_position),
                       options_.configuration.code());
  }
  if (solution->singularity.any())
    return fmt::format("start position {}: {}", mm(tool_position), solution->singularity.describe());
  q_ = target_ = solution->q;
  last_solved_.reset();
  reset_orientation_ = arm_.forward(q_).rotation;
  tau_.setZero();
  counter_start_ = controller_.model().dh_angles(q_);
  if (counters_) counters_->preset(counter_start_);
  on_reset();
  return std::nullopt;
}

Vec3 PumaArm::tool_position() const { return arm_.forward(q_).position; }

double PumaArm::tool_rotation() const { return yaw_from(reset_orientation_, arm_.forward(q_).rotation); }

Mat3 PumaArm::orientation(double rotation) const {
  // Unturned, exactly the reset's orientation: a run that never turns the tool is bit for bit the same.
  if (rotation == 0.0) return tool_rotation_;
  return Eigen::AngleAxisd(rotation, Vec3::UnitZ()).toRotationMatrix() * tool_rotation_;
}

std::optional<Joints> PumaArm::target_for(const ToolPose& pose, double dt) {
  if (fault_) return std::nullopt;
  const Vec3& setpoint = pose.position;
  if (!all_finite(setpoint) || !std::isfinite(pose.rotation) || !(dt > 0) || !std::isfinite(dt)) {
    stop(fmt::format("setpoint {} turned {} rad for {} s: not a finite pose and a step > 0", mm(setpoint),
                     pose.rotation, dt));
    return std::nullopt;
  }
  if (last_solved_ && same_bits(last_solved_->setpoint.position, setpoint) &&
      std::bit_cast<std::uint64_t>(last_solved_->setpoint.rotation) == std::bit_cast<std::uint64_t>(pose.rotation) &&
      same_bits(last_solved_->from, target_))
    return last_solved_->q;
  // The posture chosen at reset is kept: changing it would swing the arm through a singularity.
  const Pose target{orientation(pose.rotation), setpoint};
  const auto solution = controller_.nearest(target, target_, posture(), options_.singularity);
  if (!solution) {
    const IkSolutions all = controller_.inverse(target, options_.singularity);
    if (all.count == 0) {
      stop(fmt::format("setpoint {}: {}", mm(setpoint), describe(all.failure)));
      return std::nullopt;
    }
    // Name the joint that leaves its limits.
    for (const IkSolution& s : all) {
      if (s.configuration != options_.configuration || !s.joint_outside_limits) continue;
      const auto& spec = controller_.model().joints[static_cast<std::size_t>(*s.joint_outside_limits)];
      stop(fmt::format("setpoint {}: joint {} ({}) would leave its limits [{:.0f}, {:.0f}] deg, at {:.1f} deg",
                       mm(setpoint), *s.joint_outside_limits + 1, spec.name, units::to_deg(spec.lower),
                       units::to_deg(spec.upper), units::to_deg(s.q[*s.joint_outside_limits])));
      return std::nullopt;
    }
    stop(fmt::format("setpoint {}: no posture within the joint limits", mm(setpoint)));
    return std::nullopt;
  }
  if (solution->singularity.any()) {
    stop(fmt::format("setpoint {}: {}", mm(setpoint), solution->singularity.describe()));
    return std::nullopt;
  }
  last_solved_ = {pose, target_, solution->q};
  return solution->q;
}

void PumaArm::update_counters() {
  if (!counters_) return;
  const Joints theta = controller_.model().dh_angles(q_);
  const auto& coupling = controller_.model().coupling;
  counters_->follow(coupling ? coupling->couple(theta, counter_start_) : theta);
}

std::vector<std::string> PumaArm::trace_columns() const {
  std::vector<std::string> cols;
  for (int i = 1; i <= kJoints; ++i) cols.push_back(fmt::format("q{}_deg", i));
  if (counters_)
    for (int i = 1; i <= kJoints; ++i) cols.push_back(fmt::format("count{}", i));
  if (has_torques_)
    for (int i = 1; i <= kJoints; ++i) cols.push_back(fmt::format("tau{}_nm", i));
  return cols;
}

void PumaArm::append_trace_values(std::vector<double>& row) const {
  for (int i = 0; i < kJoints; ++i) row.push_back(units::to_deg(q_[i]));
  if (counters_)
    for (const std::int16_t c : counters_->signed_counts()) row.push_back(c);
  if (has_torques_) {
    const Joints tau = torques();
    for (int i = 0; i < kJoints; ++i) row.push_back(tau[i]);
  }
}

// ---- KinematicArm ----

namespace {
std::optional<Dynamics> demand_model(const RobotModel& arm) {
  if (!arm.links) return std::nullopt;
  DynamicsOptions o;
  o.motor_inertia = o.friction = arm.drives.has_value();
  return Dynamics(arm, o);
}
}  // namespace

KinematicArm::KinematicArm(RobotModel arm, RobotModel controller, ArmOptions options)
    : PumaArm(arm, std::move(controller), options, "kinematic", arm.links.has_value()), dynamics_(demand_model(arm)) {}

void KinematicArm::on_reset() {
  qd_.setZero();
  qdd_.setZero();
  moved_ = false;
}

Joints KinematicArm::torques() const {
  if (!dynamics_) return tau_;
  return moved_ ? dynamics_->inverse(q_, qd_, qdd_) : dynamics_->gravity(q_);
}

void KinematicArm::step(const ToolPose& setpoint, double dt) {
  const std::optional<Joints> target = target_for(setpoint, dt);
  // Holding (after a fault) is motion at rest.
  const Joints q_next = target ? *target : q_;
  const Joints qd_next = target ? Joints((q_next - q_) / dt) : Joints::Zero();
  qdd_ = target ? Joints((qd_next - qd_) / dt) : Joints::Zero();
  q_ = target_ = q_next;
  qd_ = qd_next;
  moved_ = true;
  update_counters();
}

// ---- DynamicArm ----

DynamicArm::DynamicArm(RobotModel arm, RobotModel controller, ArmOptions options, ServoOptions servo)
    : PumaArm(arm, std::move(controller), options, "dynamic", true),
      servo_(servo),
      plant_(arm, plant_options(servo, true)),
      feedforward_(arm, plant_options(servo, false)),
      limit_(arm.max_joint_torque()) {
  if (!(servo.period > 0) || !(servo.natural_frequency > 0) || !(servo.damping > 0) || !(servo.integral_time > 0) ||
      !(servo.saturation_fault_time > 0) || !(servo.coulomb_smoothing > 0) || !(servo.payload.mass >= 0))
    throw std::invalid_argument(
        "servo options: period, natural frequency, damping, integral time, saturation fault time and Coulomb smoothing "
        "must be > 0, and the payload mass >= 0");
}

void DynamicArm::on_reset() {
  qd_.setZero();
  integral_.setZero();
  ref_velocity_.setZero();
  saturated_.fill(false);
  saturated_for_ = 0.0;
  // Gains for the chosen bandwidth against each joint's own inertia (with its rotor) at reset.
  const Joints inertia = feedforward_.inertia(q_).diagonal();
  const double w = servo_.natural_frequency;
  kp_ = inertia * (w * w);
  kd_ = inertia * (2.0 * servo_.damping * w);
  ki_ = kp_ / servo_.integral_time;
  tau_ = feedforward_.gravity(q_);
}

void DynamicArm::step(const ToolPose& setpoint, double dt) {
  const Joints from = target_;
  if (const auto target = target_for(setpoint, dt)) target_ = *target;
  const int ticks = std::max(1, static_cast<int>(std::lround(dt / servo_.period)));
  const double h = dt / ticks;
  // The reference moves at constant velocity across the step; its acceleration is the change of
  // that velocity spread over the step.
  const Joints velocity = (target_ - from) / dt;
  const Joints acceleration = (velocity - ref_velocity_) / dt;
  ref_velocity_ = velocity;
  // Each servo period compares the arm with the reference at its start.
  for (int k = 0; k < ticks; ++k)
    servo_tick(from + (target_ - from) * (static_cast<double>(k) / ticks), velocity, acceleration, h);
  update_counters();
}

void DynamicArm::servo_tick(const Joints& q_ref, const Joints& qd_ref, const Joints& qdd_ref, double h) {
  const Joints error = q_ref - q_;
  Joints command = kp_.cwiseProduct(error) + kd_.cwiseProduct(qd_ref - qd_) + ki_.cwiseProduct(integral_);
  switch (servo_.feedforward) {
    case Feedforward::none: break;
    case Feedforward::gravity: command += feedforward_.gravity(q_ref); break;
    case Feedforward::inverse_dynamics: command += feedforward_.inverse(q_ref, qd_ref, qdd_ref); break;
  }
  bool any = false;
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    saturated_[k] = std::abs(command[i]) > limit_[i];
    any = any || saturated_[k];
    tau_[i] = std::clamp(command[i], -limit_[i], limit_[i]);
    if (!saturated_[k]) integral_[i] += error[i] * h;  // no wind-up against the limit
  }
  // RK4 with the torque held over the servo period.
  const auto accel = [&](const Joints& q, const Joints& qd) { return plant_.forward(q, qd, tau_); };
  const Joints a1 = accel(q_, qd_);
  const Joints a2 = accel(q_ + 0.5 * h * qd_, qd_ + 0.5 * h * a1);
  const Joints v2 = qd_ + 0.5 * h * a1;
  const Joints a3 = accel(q_ + 0.5 * h * v2, qd_ + 0.5 * h * a2);
  const Joints v3 = qd_ + 0.5 * h * a2;
  const Joints a4 = accel(q_ + h * v3, qd_ + h * a3);
  const Joints v4 = qd_ + h * a3;
  q_ += h / 6.0 * (qd_ + 2.0 * v2 + 2.0 * v3 + v4);
  qd_ += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);

  saturated_for_ = any ? saturated_for_ + h : 0.0;
  if (saturated_for_ >= servo_.saturation_fault_time && !fault()) {
    std::string joints;
    for (int i = 0; i < kJoints; ++i)
      if (saturated_[static_cast<std::size_t>(i)]) joints += fmt::format("{}{}", joints.empty() ? "" : ", ", i + 1);
    stop(fmt::format("motor torque saturated on joint(s) {} for {:.0f} ms", joints, units::to_ms(saturated_for_)));
  }
}

std::vector<std::string> DynamicArm::trace_columns() const {
  auto cols = PumaArm::trace_columns();
  cols.emplace_back("saturated_joints");
  return cols;
}

void DynamicArm::append_trace_values(std::vector<double>& row) const {
  PumaArm::append_trace_values(row);
  row.push_back(static_cast<double>(std::count(saturated_.begin(), saturated_.end(), true)));
}

}  // namespace workcell::plant
