#pragma once
// The arm's joint velocity and torque limits checked along a planned tool motion: the joint
// velocities through the inverse kinematics and the Jacobian, the torques through the inverse
// dynamics (Newton–Euler, with the motors' inertia and friction) of the arm's robot description.
#include <cstdint>
#include <optional>
#include <string>

#include "workcell/geometry/vector.hpp"
#include "workcell/robot/dynamics.hpp"
#include "workcell/robot/kinematics.hpp"

namespace workcell::planning {

struct JointLimitExcess {
  enum class Kind : std::uint8_t {
    velocity,     // a joint faster than its limit
    torque,       // a joint's torque over its limit
    unreachable,  // no solution of the inverse kinematics in the posture (joint, value, limit unused)
  };
  Kind kind = Kind::velocity;
  int joint = 0;       // 0-based
  double value = 0.0;  // rad/s or N·m, signed
  double limit = 0.0;  // rad/s or N·m
};

// "joint 2 at 108.2 deg/s, over its velocity limit of 100.0 deg/s" (joints 1-based).
std::string describe(const JointLimitExcess& excess);

class JointLimitCheck {
 public:
  // `payload`: the mass carried at the tool frame's origin, kg. Throws std::invalid_argument when
  // the model has no link, drive or joint velocity data.
  JointLimitCheck(const robot::RobotModel& model, const robot::Configuration& posture, double payload = 0.0);

  // The first joint over a limit with the tool (pointing down, as the arm's motion controller holds
  // it) at `position`, moving with `velocity` and `acceleration` (cell frame), or the position
  // itself when it has no solution in the posture (the motion controller would fault there);
  // nullopt when there is none. Allocates nothing.
  std::optional<JointLimitExcess> check(const Vec3& position, const Vec3& velocity, const Vec3& acceleration) const;

 private:
  robot::Kinematics kinematics_;
  robot::Dynamics dynamics_;
  robot::ConfigurationFilter posture_;
  robot::Joints max_velocity_;
  robot::Joints max_torque_;
};

}  // namespace workcell::planning
