#include "workcell/plant/motion_controller.hpp"

#include <gtest/gtest.h>

using workcell::Vec3;
using namespace workcell::plant;

namespace {

constexpr double kTs = 0.0288, kTd = 0.0673;

MotionControllerConfig config() {
  MotionControllerConfig c;
  c.sample_period = kTs;
  c.preparatory_delay = kTd;
  c.quantum = 1e-6;
  c.max_speed = 1.0;
  return c;
}

TEST(MotionController, HoldsUntilTheFirstSegmentStarts) {
  MotionController mc(config(), Vec3(0.2, 0.0, 0.0));
  mc.begin_sample(0);
  ASSERT_TRUE(mc.alter({{1000, 0, 0}}).accepted());  // 1 mm
  for (std::int64_t k = 1; k < 10; ++k) mc.begin_sample(k);
  EXPECT_EQ(mc.setpoint(kTd - 1e-6).position.x(), 0.2);
}

TEST(MotionController, ReachesEachCommandTotalDelayLater) {
  // A constant-velocity command stream is reproduced exactly (the cubic is exact on lines), and
  // p[k] is reached at k·τs + τa with τa = τd + τs (4.2).
  MotionController mc(config(), Vec3::Zero());
  const double tau_a = kTd + kTs;
  for (std::int64_t k = 0; k < 40; ++k) {
    mc.begin_sample(k);
    ASSERT_TRUE(mc.alter({{2880, -1000, 0}}).accepted());
    if (k >= 8) {
      const std::int64_t j = k - 4;  // a sample whose neighbours are all known
      const Vec3 p_j = Vec3(2880e-6, -1000e-6, 0.0) * static_cast<double>(j + 1);
      EXPECT_NEAR((mc.setpoint(static_cast<double>(j) * kTs + tau_a).position - p_j).norm(), 0.0, 1e-12) << j;
    }
  }
}

TEST(MotionController, VelocityIsContinuousAcrossSegments) {
  // A step change in the commanded velocity: Q_k and Q_{k+1} share their tangent at the joint.
  MotionController mc(config(), Vec3::Zero());
  for (std::int64_t k = 0; k < 30; ++k) {
    mc.begin_sample(k);
    mc.alter({{k < 10 ? 0 : 5000, 0, 0}});
  }
  const double h = 1e-7;
  for (std::int64_t k = 5; k < 20; ++k) {
    const double t_joint = static_cast<double>(k) * kTs + kTd;
    const auto x = [&](double t) { return mc.setpoint(t).position.x(); };
    const double v_before = (x(t_joint - h) - x(t_joint - 2 * h)) / h;
    const double v_after = (x(t_joint + 2 * h) - x(t_joint + h)) / h;
    EXPECT_NEAR(v_before, v_after, 1e-3) << k;
  }
}

TEST(MotionController, RefusesIncrementOverTheSpeedLimitAndHolds) {
  MotionController mc(config(), Vec3::Zero());
  mc.begin_sample(0);
  const auto reply = mc.alter({{40000, 0, 0}});  // 40 mm in 28.8 ms = 1.39 m/s
  EXPECT_FALSE(reply.accepted());
  EXPECT_EQ(reply.refusal, AlterReply::Refusal::over_speed_limit);
  EXPECT_NE(describe(reply).find("exceeds the limit"), std::string::npos);
  EXPECT_EQ(mc.commanded().position, Vec3::Zero());
}

TEST(MotionController, LongRunsKeepABoundedHistory) {
  MotionController mc(config(), Vec3::Zero());
  for (std::int64_t k = 0; k < 100000; ++k) {
    mc.begin_sample(k);
    mc.alter({{1, 0, 0}});
  }
  EXPECT_NEAR(mc.commanded().position.x(), 0.1, 1e-12);
  // Now (t = 99999·τs) the robot is on the ramp: x = (t − τd)/τs counts.
  const double t = 99999 * kTs;
  EXPECT_NEAR(mc.setpoint(t).position.x(), (t - kTd) / kTs * 1e-6, 1e-9);
}

TEST(MotionController, TurnsTheToolAlongTheSameCubicsWithTheSameDelay) {
  // The same counts along x (µm) and about z (µrad): the rotation follows the position's path
  // exactly, so it lags the command by τa as the position does, through a step in the velocity too.
  auto c = config();
  c.rotation_quantum = 1e-6;
  MotionController mc(c, Vec3::Zero());
  const double tau_a = kTd + kTs;
  for (std::int64_t k = 0; k < 40; ++k) {
    mc.begin_sample(k);
    const std::int32_t n = k < 12 ? 0 : (k < 25 ? 3000 : 1000);
    ASSERT_TRUE(mc.alter({{n, 0, 0}, n}).accepted());
    EXPECT_EQ(mc.commanded().rotation, mc.commanded().position.x());
    const double now = static_cast<double>(k) * kTs;
    for (double u : {0.0, 0.3, 0.7}) {
      const auto p = mc.setpoint(now + u * kTs);
      EXPECT_EQ(p.rotation, p.position.x()) << k << " " << u;
    }
  }
  // Nothing turns before τd; p[k] (k = 12 is the first turn, 3000 µrad) is reached τa after it.
  MotionController lag(c, Vec3::Zero());
  for (std::int64_t k = 0; k < 20; ++k) {
    lag.begin_sample(k);
    ASSERT_TRUE(lag.alter({{}, 5000}).accepted());
    if (k >= 8) {
      const std::int64_t j = k - 4;
      EXPECT_NEAR(lag.setpoint(static_cast<double>(j) * kTs + tau_a).rotation, 5000e-6 * static_cast<double>(j + 1),
                  1e-12);
    }
  }
  EXPECT_EQ(lag.setpoint(kTd - 1e-6).rotation, 0.0);
}

TEST(MotionController, RefusesARotationOverTheWristLimitAndHolds) {
  auto c = config();
  c.rotation_quantum = 1e-5;   // rad
  c.max_rotation_speed = 1.0;  // rad/s: 28.8 mrad a sample
  c.scale_error = 0.01;        // scales positions only
  MotionController mc(c, Vec3::Zero());
  mc.begin_sample(0);
  const auto reply = mc.alter({{100, 0, 0}, 2881});  // 28.81 mrad
  EXPECT_EQ(reply.refusal, AlterReply::Refusal::over_rotation_limit);
  EXPECT_NEAR(reply.increment, 0.02881, 1e-12);
  EXPECT_NEAR(reply.limit, 0.0288, 1e-12);
  EXPECT_NE(describe(reply).find("deg exceeds the limit"), std::string::npos) << describe(reply);
  EXPECT_EQ(mc.commanded().position, Vec3::Zero());  // the whole increment is refused: the robot holds
  EXPECT_EQ(mc.commanded().rotation, 0.0);
  ASSERT_TRUE(mc.alter({{100, 0, 0}, -2879}).accepted());
  EXPECT_DOUBLE_EQ(mc.commanded().rotation, -0.02879);
  EXPECT_DOUBLE_EQ(mc.commanded().position.x(), 100e-6 * 1.01);
}

}  // namespace
