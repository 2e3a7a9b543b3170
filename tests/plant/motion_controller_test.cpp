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
  ASSERT_TRUE(mc.alter({1000, 0, 0}).accepted());  // 1 mm
  for (std::int64_t k = 1; k < 10; ++k) mc.begin_sample(k);
  EXPECT_EQ(mc.setpoint(kTd - 1e-6).x(), 0.2);
}

TEST(MotionController, ReachesEachCommandTotalDelayLater) {
  // A constant-velocity command stream is reproduced exactly (the cubic is exact on lines), and
  // p[k] is reached at k·τs + τa with τa = τd + τs (4.2).
  MotionController mc(config(), Vec3::Zero());
  const double tau_a = kTd + kTs;
  for (std::int64_t k = 0; k < 40; ++k) {
    mc.begin_sample(k);
    ASSERT_TRUE(mc.alter({2880, -1000, 0}).accepted());
    if (k >= 8) {
      const std::int64_t j = k - 4;  // a sample whose neighbours are all known
      const Vec3 p_j = Vec3(2880e-6, -1000e-6, 0.0) * static_cast<double>(j + 1);
      EXPECT_NEAR((mc.setpoint(static_cast<double>(j) * kTs + tau_a) - p_j).norm(), 0.0, 1e-12) << j;
    }
  }
}

TEST(MotionController, VelocityIsContinuousAcrossSegments) {
  // A step change in the commanded velocity: Q_k and Q_{k+1} share their tangent at the joint.
  MotionController mc(config(), Vec3::Zero());
  for (std::int64_t k = 0; k < 30; ++k) {
    mc.begin_sample(k);
    mc.alter({k < 10 ? 0 : 5000, 0, 0});
  }
  const double h = 1e-7;
  for (std::int64_t k = 5; k < 20; ++k) {
    const double t_joint = static_cast<double>(k) * kTs + kTd;
    const double v_before = (mc.setpoint(t_joint - h).x() - mc.setpoint(t_joint - 2 * h).x()) / h;
    const double v_after = (mc.setpoint(t_joint + 2 * h).x() - mc.setpoint(t_joint + h).x()) / h;
    EXPECT_NEAR(v_before, v_after, 1e-3) << k;
  }
}

TEST(MotionController, RefusesIncrementOverTheSpeedLimitAndHolds) {
  MotionController mc(config(), Vec3::Zero());
  mc.begin_sample(0);
  const auto reply = mc.alter({40000, 0, 0});  // 40 mm in 28.8 ms = 1.39 m/s
  EXPECT_FALSE(reply.accepted());
  EXPECT_EQ(reply.refusal, AlterReply::Refusal::over_speed_limit);
  EXPECT_NE(describe(reply).find("exceeds the limit"), std::string::npos);
  EXPECT_EQ(mc.commanded(), Vec3::Zero());
}

TEST(MotionController, LongRunsKeepABoundedHistory) {
  MotionController mc(config(), Vec3::Zero());
  for (std::int64_t k = 0; k < 100000; ++k) {
    mc.begin_sample(k);
    mc.alter({1, 0, 0});
  }
  EXPECT_NEAR(mc.commanded().x(), 0.1, 1e-12);
  // Now (t = 99999·τs) the robot is on the ramp: x = (t − τd)/τs counts.
  const double t = 99999 * kTs;
  EXPECT_NEAR(mc.setpoint(t).x(), (t - kTd) / kTs * 1e-6, 1e-9);
}

}  // namespace
