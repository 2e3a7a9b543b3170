#pragma once
// Rigid-body dynamics of the arm: recursive Newton-Euler inverse dynamics (thesis appendix G, with its
// typos corrected: docs/robot.md), the joint-space inertia matrix (composite rigid bodies), and the
// forward dynamics. Gravity acts along -z of the base frame.
#include "workcell/robot/chain.hpp"

namespace workcell::robot {

// A load carried by the tool: mass, centre of mass and inertia about it, in the tool frame.
struct Payload {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};

struct DynamicsOptions {
  double gravity = 9.81;      // m/s^2
  bool motor_inertia = true;  // add G^2 Jm to each joint
  bool friction = true;       // viscous and Coulomb friction of the motors, referred through G
  // 0: Coulomb friction switches with the sign of the joint velocity (Corke's toolbox). > 0: it
  // grows as tanh(|qd| / smoothing), which an integrator with a fixed step can follow.
  double coulomb_smoothing = 0.0;  // rad/s
  Payload payload;
};

class Dynamics {
 public:
  // Throws std::invalid_argument when the model lacks link data (or drive data for motor terms).
  Dynamics(const RobotModel& model, const DynamicsOptions& options = {});

  const DynamicsOptions& options() const { return options_; }
  const Chain& chain() const { return chain_; }

  // Joint torques for the motion (q, qd, qdd), including the optional motor and friction terms.
  Joints inverse(const Joints& q, const Joints& qd, const Joints& qdd) const;
  Joints gravity(const Joints& q) const;
  // M(q), including G^2 Jm on the diagonal when motor inertia is on.
  Mat6 inertia(const Joints& q) const;
  // Joint accelerations under the joint torques tau.
  Joints forward(const Joints& q, const Joints& qd, const Joints& tau) const;
  // Friction torque the motors must overcome at joint velocity qd (zero when friction is off).
  Joints friction(const Joints& qd) const;

 private:
  struct Body {
    double mass = 0.0;
    Vec3 com = Vec3::Zero();      // in its joint frame
    Mat3 inertia = Mat3::Zero();  // about the centre of mass, joint-frame axes
  };
  Joints rigid_body(const Joints& q, const Joints& qd, const Joints& qdd, double g) const;

  Chain chain_;
  DynamicsOptions options_;
  std::array<Body, kJoints> body_{};
  Joints rotor_inertia_ = Joints::Zero();     // G^2 Jm
  Joints viscous_ = Joints::Zero();           // G^2 B
  Joints coulomb_positive_ = Joints::Zero();  // |G| Tc+
  Joints coulomb_negative_ = Joints::Zero();  // |G| Tc-
};

}  // namespace workcell::robot
