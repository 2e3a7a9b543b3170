// A part's drift on the belt: the step, the slow drift and the seeded vibration.
#include "workcell/cell/drift.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace workcell;
using namespace workcell::cell;

namespace {

TEST(PartDrift, OffByDefault) {
  const PartDriftConfig c;
  EXPECT_FALSE(c.any());
  PartDrift d(c);
  const auto o = d.advance(5.0);
  EXPECT_EQ(o.translation, Vec3::Zero());
  EXPECT_EQ(o.rotation, 0.0);
}

TEST(PartDrift, AStepAndASlowDriftAdd) {
  PartDriftConfig c;
  c.step_time = 2.0;
  c.step = Vec3(0.004, -0.003, 0.0);
  c.step_rotation = 0.05;
  c.rate_start = 3.0;
  c.rate_end = 4.0;
  c.rate = Vec3(0.002, 0.0, 0.0);
  c.rotation_rate = 0.01;
  ASSERT_TRUE(c.any());
  PartDrift d(c);
  EXPECT_EQ(d.advance(1.999).translation, Vec3::Zero());
  const auto at_step = d.advance(2.0);
  EXPECT_NEAR((at_step.translation - c.step).norm(), 0, 1e-15);
  EXPECT_NEAR(at_step.rotation, 0.05, 1e-15);
  const auto halfway = d.advance(3.5);
  EXPECT_NEAR(halfway.translation.x(), 0.004 + 0.001, 1e-15);
  EXPECT_NEAR(halfway.rotation, 0.05 + 0.005, 1e-15);
  const auto after = d.advance(10.0);  // the slow drift stops at rate_end
  EXPECT_NEAR(after.translation.x(), 0.006, 1e-15);
  EXPECT_NEAR(after.translation.y(), -0.003, 1e-15);
  EXPECT_EQ(after.translation.z(), 0.0);
}

TEST(PartDrift, VibrationIsSeededAndHasItsSigma) {
  PartDriftConfig c;
  c.vibration = 0.001;
  c.vibration_rotation = 0.01;
  c.vibration_time_constant = 0.1;
  c.seed = 3;
  PartDrift a(c), b(c);
  double sum_xx = 0, sum_rr = 0;
  const int n = 200000;
  for (int i = 1; i <= n; ++i) {
    const double t = i * 0.001;
    const auto oa = a.advance(t);
    const auto ob = b.advance(t);
    ASSERT_EQ(oa.translation, ob.translation);  // the same seed, the same drift
    sum_xx += oa.translation.x() * oa.translation.x();
    sum_rr += oa.rotation * oa.rotation;
  }
  // 200 s is 2000 correlation times: the sample σ within about 5 % of the process's.
  EXPECT_NEAR(std::sqrt(sum_xx / n), 0.001, 0.0001);
  EXPECT_NEAR(std::sqrt(sum_rr / n), 0.01, 0.001);
  PartDriftConfig other_seed = c;
  other_seed.seed = 4;
  EXPECT_NE(PartDrift(other_seed).advance(0.001).translation, PartDrift(c).advance(0.001).translation);
}

}  // namespace
