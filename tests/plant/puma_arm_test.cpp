// The PUMA arms of the plant: exact following, servo tracking and holding, stops with a reason,
// saturation, the counters with the thesis's controller model, and the trace columns.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "../robot/support.hpp"
#include "workcell/plant/cartesian_point_arm.hpp"
#include "workcell/plant/puma_arm.hpp"

namespace workcell::plant {
namespace {

namespace support = robot::support;
using robot::CounterReader;
using robot::Pose;

const Vec3 kStart(0.45, -0.15, -0.25);  // in front of the robot, below the shoulder

// Along +x at up to 200 mm/s, with half-cosine speed ramps of 0.25 s at both ends.
Vec3 line_setpoint(double t, double duration) {
  constexpr double v = 0.2, ramp = 0.25;
  const auto ramped = [&](double s) { return 0.5 * v * (s - ramp / M_PI * std::sin(M_PI * s / ramp)); };
  double x;
  if (t < ramp)
    x = ramped(t);
  else if (t <= duration - ramp)
    x = ramped(ramp) + v * (t - ramp);
  else
    x = v * (duration - ramp) - ramped(duration - t);
  return kStart + Vec3(x, 0, 0);
}

// Steps the arm along the line of line_setpoint() every 4 ms for 1.5 s, calling `check` with each
// setpoint after the step; stops at the first fault.
template <class Check>
void follow_line(Arm& arm, Check check) {
  constexpr double dt = 4e-3, duration = 1.5;
  for (double t = dt; t <= duration + 1e-9; t += dt) {
    const Vec3 sp = line_setpoint(t, duration);
    arm.step({sp}, dt);
    ASSERT_FALSE(arm.fault()) << *arm.fault();
    check(sp);
  }
}

// Corke's PUMA with the waist limited to ±20°.
RobotModel waist_limited() {
  RobotModel model = support::puma560();
  model.joints[0].lower = -20 * M_PI / 180;
  model.joints[0].upper = 20 * M_PI / 180;
  return model;
}

// Moves the arm sideways at 200 mm/s from kStart until it faults (10 s at most); the last setpoint.
Vec3 drive_sideways_until_fault(Arm& arm) {
  Vec3 sp = kStart;
  for (int steps = 0; !arm.fault() && steps < 10000; ++steps) {
    sp.y() += 0.2 * 1e-3;
    arm.step({sp}, 1e-3);
  }
  return sp;
}

bool points_down(const PumaArm& arm) {
  const Mat3 r = arm.arm_kinematics().forward(arm.joints()).rotation;
  return (r.col(2) - Vec3(0, 0, -1)).norm() < 1e-9;
}

TEST(KinematicArm, FollowsEverySetpointExactlyWithTheToolPointingDown) {
  const RobotModel model = support::puma560();
  KinematicArm arm(model, model);
  ASSERT_FALSE(arm.reset(kStart));
  EXPECT_LT((arm.tool_position() - kStart).norm(), 1e-12);
  EXPECT_TRUE(points_down(arm));
  EXPECT_EQ(arm.controller_kinematics().configuration(arm.joints()), (Configuration{true, true, true}));
  // At rest the torques are those that hold the arm against gravity.
  EXPECT_LT((arm.torques() - Dynamics(model).gravity(arm.joints())).norm(), 1e-9);
  constexpr double dt = 4e-3, duration = 1.5;
  for (double t = dt; t <= duration + 1e-9; t += dt) {
    const Vec3 sp = line_setpoint(t, duration);
    arm.step({sp}, dt);
    ASSERT_FALSE(arm.fault()) << *arm.fault();
    EXPECT_LT((arm.tool_position() - sp).norm(), 1e-9);
    EXPECT_TRUE(points_down(arm));
  }
  EXPECT_NEAR(arm.tool_position().x(), kStart.x() + 0.25, 1e-3);
}

// At rest the setpoint repeats bit for bit and is not solved again: the joints are still exactly
// those the inverse kinematics gives from the previous ones.
TEST(KinematicArm, ARepeatedSetpointGivesTheJointsASolveGives) {
  const RobotModel model = support::puma560();
  KinematicArm arm(model, model);
  ASSERT_FALSE(arm.reset(kStart));
  const Vec3 sp = kStart + Vec3(0.03, 0.02, -0.01);
  const Mat3 pointing_down = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Pose target{pointing_down, sp};
  for (int k = 0; k < 3; ++k) {
    const Joints before = arm.joints();
    arm.step({sp}, 1e-3);
    const auto solved = arm.controller_kinematics().nearest(target, before, ConfigurationFilter::parse("ruf"));
    ASSERT_TRUE(solved);
    EXPECT_EQ(arm.joints(), solved->q);
  }
  EXPECT_LT((arm.tool_position() - sp).norm(), 1e-12);
}

TEST(KinematicArm, TurnsItsToolAboutTheBaseZAsCommanded) {
  // Along x and turning to 30° at 60°/s: the forward kinematics of the joints give the setpoint's
  // rotation, the tool still pointing down, and the turn is about the tool point.
  const RobotModel model = support::puma560();
  KinematicArm arm(model, model);
  ASSERT_FALSE(arm.reset(kStart));
  const Mat3 start = arm.arm_kinematics().forward(arm.joints()).rotation;
  EXPECT_NEAR(arm.tool_rotation(), 0.0, 1e-15);
  constexpr double dt = 4e-3, duration = 1.5;
  for (double t = dt; t <= duration + 1e-9; t += dt) {
    const ToolPose sp{line_setpoint(t, duration), std::min(t, 0.5) * M_PI / 3};
    arm.step(sp, dt);
    ASSERT_FALSE(arm.fault()) << *arm.fault();
    const Mat3 r = arm.arm_kinematics().forward(arm.joints()).rotation;
    const Mat3 expected = Eigen::AngleAxisd(sp.rotation, Vec3::UnitZ()).toRotationMatrix() * start;
    EXPECT_LT((r - expected).norm(), 1e-9) << t;
    EXPECT_NEAR(arm.tool_rotation(), sp.rotation, 1e-9) << t;
    EXPECT_LT((arm.tool_position() - sp.position).norm(), 1e-9);
    EXPECT_TRUE(points_down(arm));
  }
  EXPECT_NEAR(arm.tool_rotation(), M_PI / 6, 1e-9);
  arm.step({kStart, std::nan("")}, dt);  // a rotation that is not a number stops it
  EXPECT_TRUE(arm.fault());
}

TEST(DynamicArm, FollowsATurnOfTheTool) {
  const RobotModel model = support::puma560();
  DynamicArm arm(model, model);
  ASSERT_FALSE(arm.reset(kStart));
  for (int k = 1; k <= 1500; ++k) arm.step({kStart, std::min(k * 1e-3, 0.5) * M_PI / 9}, 1e-3);  // to 10° at 20°/s
  ASSERT_FALSE(arm.fault()) << *arm.fault();
  EXPECT_NEAR(arm.tool_rotation(), M_PI / 18, 1e-4);
  EXPECT_LT((arm.tool_position() - kStart).norm(), 1e-4);
}

TEST(CartesianPointArm, KeepsTheRotationItIsGiven) {
  CartesianPointArm arm;
  ASSERT_FALSE(arm.reset(kStart));
  arm.step({kStart, 0.25}, 1e-3);
  EXPECT_EQ(arm.tool_rotation(), 0.25);
  ASSERT_FALSE(arm.reset(kStart));
  EXPECT_EQ(arm.tool_rotation(), 0.0);
}

TEST(KinematicArm, StopsWithAReasonAtAJointLimitAndHolds) {
  const RobotModel model = waist_limited();
  KinematicArm arm(model, model);
  ASSERT_FALSE(arm.reset(kStart));
  drive_sideways_until_fault(arm);
  ASSERT_TRUE(arm.fault());
  EXPECT_NE(arm.fault()->find("joint 1 (waist) would leave its limits [-20, 20] deg"), std::string::npos)
      << *arm.fault();
  EXPECT_LE(arm.joints()[0], 20 * M_PI / 180);
  const Joints held = arm.joints();
  arm.step({kStart}, 1e-3);
  EXPECT_EQ(arm.joints(), held);
  EXPECT_TRUE(arm.fault());
  EXPECT_FALSE(arm.reset(kStart));  // a reset clears the fault
  EXPECT_FALSE(arm.fault());
}

TEST(KinematicArm, StopsBeforeASingularityAndOutOfReach) {
  const RobotModel model = support::puma560();
  KinematicArm arm(model, model);
  ASSERT_FALSE(arm.reset(kStart));
  Vec3 sp = kStart;
  while (!arm.fault() && sp.x() > 0) {
    sp.x() -= 0.2e-3;  // towards the robot: the forearm turns vertical over the wrist
    arm.step({sp}, 1e-3);
  }
  ASSERT_TRUE(arm.fault());
  EXPECT_NE(arm.fault()->find("wrist singularity"), std::string::npos) << *arm.fault();
  ASSERT_FALSE(arm.reset(kStart));
  arm.step({Vec3(2.0, 0.0, 0.0)}, 1e-3);
  ASSERT_TRUE(arm.fault());
  EXPECT_NE(arm.fault()->find("out of reach"), std::string::npos) << *arm.fault();
  EXPECT_TRUE(arm.reset(Vec3(0.0, 0.0, 2.0)));  // unreachable start
  arm.step({Vec3(std::nan(""), 0, 0)}, 1e-3);
  EXPECT_TRUE(arm.fault());
}

TEST(KinematicArm, WithTheThesisControllerTheCountersGiveTheToolBack) {
  // The real arm is puma560 with the thesis's flange; the controller has the thesis's nominal
  // lengths, counters and coupling. Its inverse kinematics misplaces the tool by about a millimetre,
  // and forward kinematics from its own counters sees (almost) where it thinks the tool is.
  RobotModel real = support::puma560();
  real.tool = Pose{Mat3::Identity(), Vec3(0, 0, 0.05625)};
  const RobotModel thesis = support::puma560_thesis();
  KinematicArm arm(real, thesis);
  ASSERT_FALSE(arm.reset(kStart));
  ASSERT_NE(arm.counters(), nullptr);
  CounterReader reader(*thesis.encoders, arm.counters()->registers());
  const Kinematics nominal(thesis);
  double worst_real = 0, worst_read = 0;
  follow_line(arm, [&](const Vec3& sp) {
    worst_real = std::max(worst_real, (arm.tool_position() - sp).norm());
    const Joints theta = thesis.coupling->compensate(reader.read(arm.counters()->registers()), arm.counter_start());
    worst_read = std::max(worst_read, (nominal.forward(thesis.joint_coordinates(theta)).position - sp).norm());
  });
  EXPECT_GT(worst_real, 0.1e-3);
  EXPECT_LT(worst_real, 3e-3);
  EXPECT_LT(worst_read, 0.5e-3);  // counter quantisation: about 0.02 deg per count over 0.7 m
  EXPECT_FALSE(arm.counters()->missed_edges());
}

TEST(KinematicArm, TraceColumnsMatchTheirValues) {
  const RobotModel model = support::puma560();
  KinematicArm arm(model, support::puma560_thesis());
  ASSERT_FALSE(arm.reset(kStart));
  const auto cols = arm.trace_columns();
  ASSERT_EQ(cols.size(), 18U);
  EXPECT_EQ(cols.front(), "q1_deg");
  EXPECT_EQ(cols[6], "count1");
  EXPECT_EQ(cols.back(), "tau6_nm");
  std::vector<double> row;
  arm.append_trace_values(row);
  ASSERT_EQ(row.size(), cols.size());
  EXPECT_NEAR(row[1], arm.joints()[1] * 180 / M_PI, 1e-12);
  EXPECT_EQ(row[7], arm.counters()->signed_counts()[1]);
  EXPECT_EQ(row[13], arm.torques()[1]);
}

TEST(DynamicArm, HoldsTheArmAtRestAgainstGravity) {
  const RobotModel model = support::puma560();
  for (const Feedforward ff : {Feedforward::inverse_dynamics, Feedforward::gravity, Feedforward::none}) {
    ServoOptions servo;
    servo.feedforward = ff;
    DynamicArm arm(model, model, {}, servo);
    ASSERT_FALSE(arm.reset(kStart));
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {  // 2 s
      arm.step({kStart}, 1e-3);
      worst = std::max(worst, (arm.tool_position() - kStart).norm());
    }
    EXPECT_FALSE(arm.fault());
    // Without feedforward the integral action has to pick up the weight: it sags, then recovers.
    EXPECT_LT(worst, ff == Feedforward::none ? 2e-3 : 1e-6);
    EXPECT_LT((arm.tool_position() - kStart).norm(), 0.01e-3);
    EXPECT_LT(arm.velocities().norm(), 1e-3);
  }
}

TEST(DynamicArm, HoldsAnUnknownPayloadOnceTheIntegralHasTakenIt) {
  ServoOptions servo;
  servo.payload.mass = 2.0;
  DynamicArm arm(support::puma560(), support::puma560(), {}, servo);
  ASSERT_FALSE(arm.reset(kStart));
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    arm.step({kStart}, 1e-3);
    worst = std::max(worst, (arm.tool_position() - kStart).norm());
  }
  EXPECT_FALSE(arm.fault());
  EXPECT_GT(worst, 0.05e-3);  // the servo did not know about it
  EXPECT_LT(worst, 2e-3);
  EXPECT_LT((arm.tool_position() - kStart).norm(), 0.01e-3);
}

TEST(DynamicArm, TracksAStraightLineAt200MillimetresPerSecondWithinItsTorqueLimits) {
  const RobotModel model = support::puma560();
  const Joints limit = model.max_joint_torque();
  for (const Feedforward ff : {Feedforward::inverse_dynamics, Feedforward::gravity}) {
    ServoOptions servo;
    servo.feedforward = ff;
    DynamicArm arm(model, model, {}, servo);
    ASSERT_FALSE(arm.reset(kStart));
    double worst = 0, highest = 0;
    follow_line(arm, [&](const Vec3& sp) {
      worst = std::max(worst, (arm.tool_position() - sp).norm());
      highest = std::max(highest, arm.torques().cwiseAbs().cwiseQuotient(limit).maxCoeff());
      EXPECT_EQ(arm.saturated_time(), 0.0);
    });
    EXPECT_LT(worst, ff == Feedforward::inverse_dynamics ? 0.05e-3 : 2e-3);
    EXPECT_GT(highest, 0.05);  // the motors did work
    EXPECT_LT(highest, 1.0);
    EXPECT_LT((arm.arm_kinematics().forward(arm.joints()).rotation.col(2) - Vec3(0, 0, -1)).norm(), 1e-4);
  }
}

TEST(DynamicArm, ReportsSaturationAndStopsWhenItLasts) {
  ServoOptions servo;
  servo.payload.mass = 30.0;  // far beyond the shoulder motor at this reach
  DynamicArm arm(support::puma560(), support::puma560(), {}, servo);
  const Vec3 reach(0.6, -0.15, -0.1);
  ASSERT_FALSE(arm.reset(reach));
  int steps = 0;
  bool saw_saturation = false;
  while (!arm.fault() && steps < 2000) {
    arm.step({reach}, 1e-3);
    saw_saturation = saw_saturation || arm.saturated()[1];
    ++steps;
  }
  ASSERT_TRUE(arm.fault());
  EXPECT_TRUE(saw_saturation);
  EXPECT_NE(arm.fault()->find("saturated on joint(s) 2"), std::string::npos) << *arm.fault();
  EXPECT_NEAR(std::abs(arm.torques()[1]), support::puma560().max_joint_torque()[1], 1e-9);
  std::vector<double> row;
  arm.append_trace_values(row);
  EXPECT_EQ(arm.trace_columns().back(), "saturated_joints");
  EXPECT_GE(row.back(), 1.0);
}

TEST(DynamicArm, StopsAtAJointLimitAndComesToRest) {
  const RobotModel model = waist_limited();
  DynamicArm arm(model, model);
  ASSERT_FALSE(arm.reset(kStart));
  const Vec3 sp = drive_sideways_until_fault(arm);
  ASSERT_TRUE(arm.fault());
  EXPECT_NE(arm.fault()->find("joint 1 (waist) would leave its limits"), std::string::npos) << *arm.fault();
  // It comes to rest (Coulomb friction makes the last of it a slow creep): within a second its
  // joints move less than 0.1 degree in 100 ms.
  for (int k = 0; k < 900; ++k) arm.step({sp}, 1e-3);
  const Joints before = arm.joints();
  for (int k = 0; k < 100; ++k) arm.step({sp}, 1e-3);
  EXPECT_LT((arm.joints() - before).cwiseAbs().maxCoeff(), 0.1 * M_PI / 180);
  EXPECT_LT(arm.joints()[0], 20.5 * M_PI / 180);
}

TEST(DynamicArm, NeedsTheArmsMassAndDriveData) {
  EXPECT_THROW(DynamicArm(support::puma560_thesis(), support::puma560_thesis()), std::invalid_argument);
  ServoOptions bad;
  bad.period = 0;
  EXPECT_THROW(DynamicArm(support::puma560(), support::puma560(), {}, bad), std::invalid_argument);
  // Models of different arms (or joint conventions) are refused.
  RobotModel other = support::puma560();
  other.joints[1].sign = -1;
  EXPECT_THROW(KinematicArm(support::puma560(), other), std::invalid_argument);
}

}  // namespace
}  // namespace workcell::plant
