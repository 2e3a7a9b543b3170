// Inverse dynamics, inertia matrix and forward dynamics: against KDL, against Corke's documented
// values, and against the potential energy of the arm.
#include <gtest/gtest.h>

#include "kdl_oracle.hpp"
#include "support.hpp"
#include "workcell/robot/dynamics.hpp"
#include "workcell/robot/kinematics.hpp"

namespace workcell::robot {
namespace {

constexpr int kSamples = 10000;

DynamicsOptions rigid_only() {
  DynamicsOptions o;
  o.motor_inertia = false;
  o.friction = false;
  return o;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

class DynamicsVsKdl : public ::testing::TestWithParam<RobotModel (*)()> {};

TEST_P(DynamicsVsKdl, InverseDynamicsAndInertiaAgreeOverRandomMotions) {
  const RobotModel model = GetParam()();
  const Dynamics dyn(model, rigid_only());
  const support::KdlArm kdl(model);
  std::mt19937 rng(9);
  double worst_tau = 0, worst_m = 0;
  for (int n = 0; n < kSamples; ++n) {
    const Joints q = support::random_joints(rng, model);
    const Joints qd = support::random_vector(rng, 3.0), qdd = support::random_vector(rng, 10.0);
    worst_tau = std::max(worst_tau, max_abs(dyn.inverse(q, qd, qdd) - kdl.inverse(q, qd, qdd, 9.81)));
    worst_m = std::max(worst_m, max_abs(dyn.inertia(q) - kdl.inertia(q)));
  }
  EXPECT_LT(worst_tau, 1e-8);
  EXPECT_LT(worst_m, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Models, DynamicsVsKdl, ::testing::Values(&support::puma560, &support::modified_puma));

TEST(Dynamics, PayloadAgreesWithKdlCarryingItAtTheTool) {
  for (auto make : {&support::puma560, &support::modified_puma}) {
    const RobotModel model = make();
    DynamicsOptions o = rigid_only();
    o.payload.mass = 2.5;
    o.payload.com = Vec3(0.01, -0.02, 0.1);
    o.payload.inertia = Vec3(0.004, 0.005, 0.003).asDiagonal();
    const Dynamics dyn(model, o);
    const support::KdlArm kdl(model, o.payload);
    std::mt19937 rng(2);
    for (int n = 0; n < 1000; ++n) {
      const Joints q = support::random_joints(rng, model);
      const Joints qd = support::random_vector(rng, 3.0), qdd = support::random_vector(rng, 10.0);
      ASSERT_LT(max_abs(dyn.inverse(q, qd, qdd) - kdl.inverse(q, qd, qdd, 9.81)), 1e-8);
      ASSERT_LT(max_abs(dyn.inertia(q) - kdl.inertia(q)), 1e-8);
    }
  }
}

// Values printed by the Robotics Toolbox for puma560 at qn (its unit tests, 4 decimals); they
// include the motor inertia G^2 Jm and the friction referred through G.
TEST(CorkePuma560, ToolboxValuesAtQn) {
  const RobotModel model = support::puma560();
  const Dynamics dyn(model);
  const Joints qn = *model.pose("qn");
  const Joints zero = Joints::Zero(), ones = Joints::Ones();
  Joints gravload, rne_qd, rne_qd_qdd, accel;
  gravload << 0, 31.6399, 6.0351, 0, 0.0283, 0;
  rne_qd << 29.1421, 56.5044, 16.3528, 1.2645, 1.1239, 0.5196;
  rne_qd_qdd << 32.4952, 60.8670, 17.7436, 1.4545, 1.2991, 0.7138;
  EXPECT_LT(max_abs(dyn.gravity(qn) - gravload), 1e-4);
  EXPECT_LT(max_abs(dyn.inverse(qn, zero, zero) - gravload), 1e-4);
  EXPECT_LT(max_abs(dyn.inverse(qn, ones, zero) - rne_qd), 1e-4);
  EXPECT_LT(max_abs(dyn.inverse(qn, ones, ones) - rne_qd_qdd), 1e-4);

  Mat6 inertia;
  inertia << 3.6594, -0.4044, 0.1006, -0.0025, 0.0000, -0.0000,  //
      -0.4044, 4.4137, 0.3509, 0.0000, 0.0024, 0.0000,           //
      0.1006, 0.3509, 0.9378, 0.0000, 0.0015, 0.0000,            //
      -0.0025, 0.0000, 0.0000, 0.1925, 0.0000, 0.0000,           //
      0.0000, 0.0024, 0.0015, 0.0000, 0.1713, 0.0000,            //
      -0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1941;
  EXPECT_LT(max_abs(dyn.inertia(qn) - inertia), 1e-4);

  Joints qd, tau;
  qd << 0.1, 0.2, 0.8, 0.2, 0.5, 1.0;
  tau << 1.0, 3.2, 1.8, 0.1, 0.7, 4.6;
  accel << -7.4102, -9.8432, -10.9694, -4.4314, -0.9881, 21.0228;
  EXPECT_LT(max_abs(dyn.forward(qn, qd, tau) - accel), 1e-4);
}

TEST(CorkePuma560, WristTermsFromTheTable) {
  // Joint 6 turns only link 6 about its own axis, through its centre of mass: M66 = Izz6 + G6^2 Jm6,
  // and at unit speed its motor needs |G| (B |G| + Tc+).
  const RobotModel model = support::puma560();
  const Dynamics dyn(model);
  const Joints qn = *model.pose("qn");
  EXPECT_NEAR(dyn.inertia(qn)(5, 5), 0.04e-3 + 76.686 * 76.686 * 33e-6, 1e-12);
  Joints qd = Joints::Zero();
  qd[5] = 1.0;
  EXPECT_NEAR(dyn.friction(qd)[5], 76.686 * (36.7e-6 * 76.686 + 3.96e-3), 1e-12);
  qd[5] = -1.0;
  EXPECT_NEAR(dyn.friction(qd)[5], 76.686 * (-36.7e-6 * 76.686 - 10.5e-3), 1e-12);
  EXPECT_EQ(dyn.friction(Joints::Zero()), Joints::Zero());
}

TEST(Dynamics, GravityTorqueIsTheGradientOfPotentialEnergy) {
  // V(q) = sum m g z of the centres of mass, from the joint frames; tau_g = dV/dq.
  const RobotModel model = support::modified_puma();
  const Dynamics dyn(model, rigid_only());
  const Chain chain(model);
  const auto energy = [&](const Joints& q) {
    std::array<Pose, kJoints> frames;
    Pose tool;
    chain.frames(q, frames, tool);
    double v = 0;
    for (std::size_t i = 0; i < kJoints; ++i)
      v += (*model.links)[i].mass * 9.81 *
           (frames[i] * (chain.link_frame(static_cast<int>(i)) * (*model.links)[i].com)).z();
    return v;
  };
  std::mt19937 rng(8);
  for (int n = 0; n < 200; ++n) {
    const Joints q = support::random_joints(rng, model);
    Joints gradient;
    for (int i = 0; i < kJoints; ++i) {
      Joints dq = Joints::Zero();
      dq[i] = 1e-6;
      gradient[i] = (energy(q + dq) - energy(q - dq)) / 2e-6;
    }
    EXPECT_LT(max_abs(dyn.gravity(q) - gradient), 1e-6);
  }
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  const RobotModel model = support::puma560();
  DynamicsOptions o;
  o.payload.mass = 1.0;
  for (const double smoothing : {0.0, 0.01}) {
    o.coulomb_smoothing = smoothing;
    const Dynamics dyn(model, o);
    std::mt19937 rng(6);
    for (int n = 0; n < 500; ++n) {
      const Joints q = support::random_joints(rng, model);
      const Joints qd = support::random_vector(rng, 3.0), qdd = support::random_vector(rng, 10.0);
      EXPECT_LT(max_abs(dyn.forward(q, qd, dyn.inverse(q, qd, qdd)) - qdd), 1e-9);
    }
  }
}

TEST(Dynamics, MotorInertiaAndFrictionAreSeparableTerms) {
  const RobotModel model = support::puma560();
  DynamicsOptions motor = rigid_only();
  motor.motor_inertia = true;
  DynamicsOptions friction = rigid_only();
  friction.friction = true;
  const Dynamics rigid(model, rigid_only()), with_motor(model, motor), with_friction(model, friction);
  Joints rotor;
  for (int i = 0; i < kJoints; ++i) {
    const Drive& d = (*model.drives)[static_cast<std::size_t>(i)];
    rotor[i] = d.gear_ratio * d.gear_ratio * d.motor_inertia;
  }
  std::mt19937 rng(12);
  for (int n = 0; n < 200; ++n) {
    const Joints q = support::random_joints(rng, model);
    const Joints qd = support::random_vector(rng, 3.0), qdd = support::random_vector(rng, 10.0);
    EXPECT_LT(max_abs(with_motor.inverse(q, qd, qdd) - rigid.inverse(q, qd, qdd) - rotor.cwiseProduct(qdd)), 1e-9);
    EXPECT_LT(max_abs(with_motor.inertia(q) - rigid.inertia(q) - Mat6(rotor.asDiagonal())), 1e-12);
    EXPECT_LT(max_abs(with_friction.inverse(q, qd, qdd) - rigid.inverse(q, qd, qdd) - with_friction.friction(qd)),
              1e-9);
  }
  // Smoothed Coulomb friction approaches the switching one away from rest and vanishes at rest.
  DynamicsOptions smooth = friction;
  smooth.coulomb_smoothing = 0.01;
  const Dynamics smoothed(model, smooth);
  const Joints fast = Joints::Constant(1.0);
  EXPECT_LT(max_abs(smoothed.friction(fast) - with_friction.friction(fast)), 1e-12);
  EXPECT_LT(max_abs(smoothed.friction(Joints::Constant(1e-6))), 0.01);
}

TEST(Dynamics, NeedsMassData) {
  EXPECT_THROW(Dynamics(support::puma560_thesis()), std::invalid_argument);
  RobotModel no_drives = support::puma560();
  no_drives.drives.reset();
  EXPECT_THROW(Dynamics{no_drives}, std::invalid_argument);
  EXPECT_NO_THROW(Dynamics(no_drives, rigid_only()));
}

}  // namespace
}  // namespace workcell::robot
