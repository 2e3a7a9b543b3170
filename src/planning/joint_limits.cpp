#include "workcell/planning/joint_limits.hpp"

#include "workcell/geometry/units.hpp"

#include <fmt/core.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace workcell::planning {

namespace {

using robot::Joints;

// The tool's z along the base's −z, its x along the conveyor: the motion controller's orientation
// (plant/puma_arm.cpp).
const robot::Mat3 kPointingDown = (robot::Mat3() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();

// The step of the finite difference that gives J̇·q̇, s.
constexpr double kJacobianStep = 1e-4;

robot::DynamicsOptions carrying(double payload) {
  robot::DynamicsOptions options;
  options.payload.mass = payload;
  return options;
}

}  // namespace

std::string describe(const JointLimitExcess& excess) {
  switch (excess.kind) {
    case JointLimitExcess::Kind::velocity:
      return fmt::format("joint {} at {:.1f} deg/s, over its velocity limit of {:.1f} deg/s", excess.joint + 1,
                         units::to_deg(excess.value), units::to_deg(excess.limit));
    case JointLimitExcess::Kind::torque:
      return fmt::format("joint {} at {:.1f} N·m, over its torque limit of {:.1f} N·m", excess.joint + 1, excess.value,
                         excess.limit);
    case JointLimitExcess::Kind::unreachable:
      return "a point where the arm has no solution in its posture with the tool pointing down";
  }
  return "?";
}

JointLimitCheck::JointLimitCheck(const robot::RobotModel& model, const robot::Configuration& posture, double payload)
    : kinematics_(model), dynamics_(model, carrying(payload)), posture_{posture.right, posture.up, posture.flip} {
  if (!model.max_velocity)
    throw std::invalid_argument(model.name + " (" + model.source + ") gives no joint velocity limits");
  max_velocity_ = *model.max_velocity;
  max_torque_ = model.max_joint_torque();
}

std::optional<JointLimitExcess> JointLimitCheck::check(const Vec3& position, const Vec3& velocity,
                                                       const Vec3& acceleration) const {
  const auto solution = kinematics_.nearest({kPointingDown, position}, Joints::Zero(), posture_);
  if (!solution) return JointLimitExcess{JointLimitExcess::Kind::unreachable};
  const Joints& q = solution->q;
  // The orientation is held: the tool's angular velocity and acceleration are zero.
  Joints twist = Joints::Zero();
  twist.head<3>() = velocity;
  const robot::Mat6 jacobian = kinematics_.jacobian(q);
  const Eigen::PartialPivLU<robot::Mat6> lu(jacobian);
  const Joints qd = lu.solve(twist);
  const Joints drift = (kinematics_.jacobian(q + kJacobianStep * qd) - jacobian) / kJacobianStep * qd;  // J̇·q̇
  Joints tool_acceleration = Joints::Zero();
  tool_acceleration.head<3>() = acceleration;
  const Joints qdd = lu.solve(tool_acceleration - drift);
  const Joints tau = dynamics_.inverse(q, qd, qdd);
  for (int j = 0; j < robot::kJoints; ++j) {
    if (!(std::abs(qd[j]) <= max_velocity_[j]))
      return JointLimitExcess{JointLimitExcess::Kind::velocity, j, qd[j], max_velocity_[j]};
    if (!(std::abs(tau[j]) <= max_torque_[j]))
      return JointLimitExcess{JointLimitExcess::Kind::torque, j, tau[j], max_torque_[j]};
  }
  return std::nullopt;
}

}  // namespace workcell::planning
