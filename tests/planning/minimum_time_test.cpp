#include "workcell/planning/minimum_time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using workcell::Vec3;
using namespace workcell::planning;

namespace {

TEST(SolveIntercept, MeetsThePartAtRobotSpeed) {
  // For random geometries the root T satisfies |C + v_c·T·x̂| = V_r·T (4.5 with |v_r| = V_r).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), speed(0.02, 0.3);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 c(-std::abs(pos(rng)) - 0.05, pos(rng) * 0.3, pos(rng) * 0.3);
    const double vc = speed(rng), vr = vc * (1.0 + std::abs(pos(rng)) * 3);
    const auto sol = solve_intercept(c, vc, vr);
    ASSERT_TRUE(sol.time) << describe(*sol.refusal);
    const double t = *sol.time;
    EXPECT_GT(t, 0.0);
    EXPECT_NEAR((c + Vec3(vc * t, 0, 0)).norm(), vr * t, 1e-12);
  }
}

TEST(SolveIntercept, DegenerateCaseRobotAsFastAsBelt) {
  // V_r = v_c: (4.8) divides by zero, the root is T = −|C|²/(2·C1·v_c).
  const Vec3 c(-0.8, 0.1, -0.15);
  const auto sol = solve_intercept(c, 0.2, 0.2);
  ASSERT_TRUE(sol.time);
  EXPECT_NEAR(*sol.time, -c.squaredNorm() / (2 * c.x() * 0.2), 1e-12);
  EXPECT_NEAR((c + Vec3(0.2 * *sol.time, 0, 0)).norm(), 0.2 * *sol.time, 1e-12);
}

TEST(SolveIntercept, AppendixDNoRealRoot) {
  // Robot slower than the belt with a large lateral offset: g < 0 and no interception.
  const Vec3 c(-0.1, 0.5, 0.0);
  const auto sol = solve_intercept(c, 0.2, 0.1);
  EXPECT_FALSE(sol.time);
  EXPECT_LT(sol.g, 0.0);
  EXPECT_NEAR(sol.speed_ratio, 0.5, 1e-12);
  ASSERT_TRUE(sol.refusal);
  EXPECT_EQ(sol.refusal->code, Refusal::Code::robot_slower_than_belt);
  EXPECT_NE(describe(*sol.refusal).find("appendix D"), std::string::npos);
}

TEST(SolveIntercept, SlowRobotCanStillMeetAnOncomingPart) {
  // r < 1 but g ≥ 0: a real root exists (appendix D), and it is the earlier meeting.
  const Vec3 c(-0.5, 0.05, 0.0);
  const auto sol = solve_intercept(c, 0.2, 0.15);
  ASSERT_TRUE(sol.time);
  EXPECT_GE(sol.g, 0.0);
  EXPECT_NEAR((c + Vec3(0.2 * *sol.time, 0, 0)).norm(), 0.15 * *sol.time, 1e-12);
}

TEST(SolveIntercept, PartAlreadyPastASlowRobot) {
  const auto sol = solve_intercept(Vec3(0.3, 0.0, 0.0), 0.2, 0.1);
  EXPECT_FALSE(sol.time);
  ASSERT_TRUE(sol.refusal);
  EXPECT_EQ(sol.refusal->code, Refusal::Code::cannot_catch_up);
  EXPECT_NE(describe(*sol.refusal).find("downstream"), std::string::npos);
}

ControllerTiming thesis_timing() { return {0.0288, 0.0673, 0.0961}; }

TEST(MinimumTime, IncrementsKeepRobotSpeedThenLandOnThePart) {
  MinimumTimeModel mt({0.2, thesis_timing()});
  PathInput in;
  in.command = Vec3(0.21, 0.3, -0.1);
  in.part = Vec3(-0.7, 0.38, -0.25);
  in.belt_speed = 0.1;
  bool landed = false;
  for (int k = 0; k < 400 && !landed; ++k) {
    in.k = k;
    const auto step = mt.step(in);
    ASSERT_FALSE(step.refusal);
    if (step.interception_completed) {
      landed = true;
      // The command lands where the part will be τa from now (the corrected 4.9).
      const Vec3 landed_at = in.command + step.increment;
      EXPECT_NEAR((landed_at - (in.part + Vec3(0.1 * 0.0961, 0, 0))).norm(), 0.0, 1e-12);
    } else {
      EXPECT_NEAR(step.increment.norm(), 0.2 * 0.0288, 1e-12);  // |v_r| = V_r
      EXPECT_EQ(step.phase, Phase::intercept);
    }
    in.command += step.increment;
    in.part.x() += 0.1 * 0.0288;
  }
  EXPECT_TRUE(landed);
  // Then it synchronises: the command leads the part by v_c·τa (4.12).
  const auto sync = mt.step(in);
  EXPECT_EQ(sync.phase, Phase::synchronise);
  EXPECT_NEAR((in.command + sync.increment - in.part).x(), 0.1 * 0.0961, 1e-12);
  EXPECT_NEAR(sync.increment.y(), 0.0, 1e-12);
}

TEST(MinimumTime, RefusesWithTheReason) {
  MinimumTimeModel mt({0.05, thesis_timing()});
  PathInput in;
  in.command = Vec3(0.21, 0.0, 0.0);
  in.part = Vec3(-0.5, 0.6, 0.0);
  in.belt_speed = 0.15;
  const auto step = mt.step(in);
  ASSERT_TRUE(step.refusal);
  EXPECT_EQ(step.increment, Vec3::Zero());
}

}  // namespace
