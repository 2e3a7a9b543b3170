#pragma once
// PUMA 560 arms for the simulated plant (built on the robot module). The motion controller turns each Cartesian tool
// setpoint into joints with the inverse kinematics of its nominal model (`controller`), the tool orientation being the
// one it had at reset (pointing down) turned about the base z by the setpoint's rotation, keeping the posture chosen
// there, and taking the solution nearest the previous joints; the
// physical arm (`arm`) then moves: exactly (KinematicArm) or through per-joint servos and its dynamics (DynamicArm).
// Both models must use the same joint coordinates (docs/robot.md).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "workcell/plant/arm.hpp"
#include "workcell/robot/counters.hpp"
#include "workcell/robot/dynamics.hpp"
#include "workcell/robot/kinematics.hpp"

namespace workcell::plant {

using robot::Configuration;
using robot::ConfigurationFilter;
using robot::Dynamics;
using robot::JointCounters;
using robot::Joints;
using robot::Kinematics;
using robot::kJoints;
using robot::Mat3;
using robot::Payload;
using robot::RobotModel;
using robot::SingularityThresholds;

struct ArmOptions {
  // Posture chosen at reset and kept. Pointing down in front of the robot, the PUMA's wrist bends
  // with q5 < 0, which Corke's convention calls flipped; "run" would need q4 = 180 deg.
  Configuration configuration{true, true, true};
  SingularityThresholds singularity;
};

// What both arms share: setpoint -> joint target, limits and singularity checks, joint counters
// (when the controller model has encoders) and the trace columns.
class PumaArm : public Arm {
 public:
  std::string_view name() const override { return name_; }
  std::optional<std::string> reset(const Vec3& tool_position) override;
  Vec3 tool_position() const override;
  // From the real arm's forward kinematics: the yaw of its tool from where it was at reset.
  double tool_rotation() const override;
  std::optional<std::string> fault() const override { return fault_; }
  std::vector<std::string> trace_columns() const override;
  void append_trace_values(std::vector<double>& row) const override;

  const Joints& joints() const { return q_; }
  // Joint torques: the ones the motion needs (kinematic) or the ones applied (dynamic).
  virtual Joints torques() const { return tau_; }
  const Kinematics& arm_kinematics() const { return arm_; }
  const Kinematics& controller_kinematics() const { return controller_; }
  // The counter board, when the controller model has encoders.
  const JointCounters* counters() const override { return counters_ ? &*counters_ : nullptr; }
  // The DH angles the counters were preset at (the thesis's theta40, theta50 for the coupling).
  Joints counter_start() const override { return counter_start_; }

 protected:
  PumaArm(RobotModel arm, RobotModel controller, ArmOptions options, std::string kind, bool has_torques);
  // The controller's joint target for a setpoint `dt` seconds on; sets the fault and returns
  // nullopt when the arm must stop.
  std::optional<Joints> target_for(const ToolPose& setpoint, double dt);
  void stop(std::string reason) { fault_ = std::move(reason); }
  const ConfigurationFilter& posture() const { return posture_; }
  // Feeds the encoders the current joints.
  void update_counters();
  virtual void on_reset() = 0;

  Kinematics arm_;
  Kinematics controller_;
  ArmOptions options_;
  Joints q_ = Joints::Zero();
  Joints target_ = Joints::Zero();
  Joints tau_ = Joints::Zero();

 private:
  std::string name_;
  Mat3 orientation(double rotation) const;  // the controller's tool orientation turned by `rotation`

  bool has_torques_;
  Mat3 tool_rotation_;                         // the controller's, at reset: pointing down
  ConfigurationFilter posture_;                // options_.configuration, as every solve asks for it
  Mat3 reset_orientation_ = Mat3::Identity();  // the real arm's, at reset
  std::optional<std::string> fault_;
  std::optional<JointCounters> counters_;
  Joints counter_start_ = Joints::Zero();
  // The last setpoint solved, the joints it was solved from and its solution: at rest the
  // setpoint repeats bit for bit, and the same question needs no second inverse kinematics.
  struct Solved {
    ToolPose setpoint;
    Joints from;
    Joints q;
  };
  std::optional<Solved> last_solved_;
};

// Joints follow the inverse kinematics of each setpoint exactly. Its torques are those of the
// arm's inverse dynamics for the motion (when the arm model has dynamics).
class KinematicArm final : public PumaArm {
 public:
  KinematicArm(RobotModel arm, RobotModel controller, ArmOptions options = {});
  void step(const ToolPose& setpoint, double dt) override;
  // Computed when asked (a trace row, every τs), not on every fine step.
  Joints torques() const override;

 private:
  void on_reset() override;
  std::optional<Dynamics> dynamics_;
  Joints qd_ = Joints::Zero();
  Joints qdd_ = Joints::Zero();
  bool moved_ = false;  // since the reset: at rest there, the torques are gravity's
};

enum class Feedforward { none, gravity, inverse_dynamics };

struct ServoOptions {
  double period = 1e-3;           // s, servo and integration step (the thesis's servo boards: 0.876 ms)
  double natural_frequency = 60;  // rad/s of each joint loop, against its inertia at reset
  double damping = 1.0;
  double integral_time = 0.1;  // s
  // Model-based feedforward from the arm's dynamics without the payload (the servo does not know it).
  Feedforward feedforward = Feedforward::inverse_dynamics;
  double saturation_fault_time = 0.1;  // s of uninterrupted saturation that stops the arm
  Payload payload;
  double coulomb_smoothing = 0.01;  // rad/s, for the integration
};

// Per-joint PID servos at `period` with motor torque limits, integrating the arm's forward dynamics
// with RK4 at the same step. The joint reference moves linearly between successive targets.
class DynamicArm final : public PumaArm {
 public:
  // Throws std::invalid_argument when the arm model lacks link or drive data.
  DynamicArm(RobotModel arm, RobotModel controller, ArmOptions options = {}, ServoOptions servo = {});
  void step(const ToolPose& setpoint, double dt) override;
  std::vector<std::string> trace_columns() const override;
  void append_trace_values(std::vector<double>& row) const override;

  const Joints& velocities() const { return qd_; }
  // Joints whose motor torque was at its limit in the last servo period.
  const std::array<bool, kJoints>& saturated() const { return saturated_; }
  double saturated_time() const { return saturated_for_; }  // s, uninterrupted, any joint

 private:
  void on_reset() override;
  void servo_tick(const Joints& q_ref, const Joints& qd_ref, const Joints& qdd_ref, double h);

  ServoOptions servo_;
  Dynamics plant_;        // the true arm, with the payload
  Dynamics feedforward_;  // what the servo knows of the arm: no payload
  Joints limit_;          // joint torque limits
  Joints kp_ = Joints::Zero(), kd_ = Joints::Zero(), ki_ = Joints::Zero();
  Joints qd_ = Joints::Zero();
  Joints integral_ = Joints::Zero();
  Joints ref_velocity_ = Joints::Zero();
  std::array<bool, kJoints> saturated_{};
  double saturated_for_ = 0.0;
};

}  // namespace workcell::plant
