// The normalised interception of appendix J against the paper's branch formulas, derived again
// (docs/design.md), and the existence condition of appendix D.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "workcell/design/intercept.hpp"

using namespace workcell::design;
using ::testing::HasSubstr;

namespace {

// (9) and (10) as corrected: r_m = −u/(μ²−1) ± √([u/(μ²−1)]² + (u² + ρ²)/(μ²−1)), u = 1 − r_im;
// the + root for μ > 1, and for μ < 1 the smaller (earlier) of the two positive roots.
double paper_branch(double mu, double r_im, double ry, double rz) {
  const double u = 1.0 - r_im, a = mu * mu - 1.0, rho2 = ry * ry + rz * rz;
  if (mu == 1.0) return (u * u + rho2) / (2.0 * u);  // (11)
  const double b = u / a, root = std::sqrt(b * b + (u * u + rho2) / a);
  return mu > 1.0 ? -b + root : -b - root;  // for μ < 1, −b = u/(1−μ²) > 0 and the root is smaller
}

}  // namespace

TEST(InterceptRoot, MatchesTheCorrectedBranchFormulasOnEitherSideOfMuOne) {
  for (double mu : {0.6, 0.8, 0.95, 1.0, 1.05, 1.5, 2.0, 4.0})
    for (double r_im : {0.05, 0.129, 0.3})
      for (double ry : {0.0, 0.135, 0.2}) {
        const auto r = normalised_intercept_time(mu, r_im, ry, 0.1);
        ASSERT_TRUE(r.r_m) << mu << " " << r.violated;
        EXPECT_NEAR(*r.r_m, paper_branch(mu, r_im, ry, 0.1), 1e-12) << "mu " << mu << " r_im " << r_im;
      }
}

TEST(InterceptRoot, IsContinuousThroughMuOne) {
  // (9) and (10) divide by μ² − 1; the conjugate form does not, so r_m(1 ± ε) → (11).
  const double at_one = paper_branch(1.0, 0.129, 0.135, 0.0);
  for (double eps : {1e-4, 1e-7, 1e-10}) {
    EXPECT_NEAR(*normalised_intercept_time(1.0 + eps, 0.129, 0.135, 0.0).r_m, at_one, 1e-3 * eps / 1e-4);
    EXPECT_NEAR(*normalised_intercept_time(1.0 - eps, 0.129, 0.135, 0.0).r_m, at_one, 1e-3 * eps / 1e-4);
  }
}

TEST(InterceptRoot, SatisfiesTheMeetingCondition) {
  // |robot path| = μ·r_m and the part has moved r_m: (u − r_m)² + ρ² = (μ r_m)² (1–6 normalised).
  for (double mu : {0.7, 1.0, 1.3, 3.0}) {
    const double u = 0.8, ry = 0.1, rz = -0.05;
    const double r = *intercept_root(mu, u, ry, rz).r_m;
    EXPECT_NEAR((u - r) * (u - r) + ry * ry + rz * rz, mu * mu * r * r, 1e-12);
  }
}

TEST(InterceptRoot, DecreasesWithMu) {
  // Fig. 3: a faster robot intercepts sooner.
  double previous = std::numeric_limits<double>::infinity();
  for (double mu = 0.5; mu <= 5.0; mu += 0.25) {
    const double r = *normalised_intercept_time(mu, 0.129, 0.135, 0.0).r_m;
    EXPECT_LT(r, previous) << mu;
    previous = r;
  }
}

TEST(InterceptRoot, PaperExample) {
  // Section 5: μ = 600/300, r_im = 0.43·300/1000, r_yom = 135/1000, r_zom = 0.
  const auto r = normalised_intercept_time(2.0, 0.129, 0.135, 0.0);
  ASSERT_TRUE(r.r_m);
  EXPECT_NEAR(*r.r_m * 1000.0 / 300.0, 0.9851, 1e-4);  // t_m, s
  EXPECT_NEAR((0.129 + *r.r_m) * 1000.0, 424.5, 0.1);  // (12): r_dm = r_im + r_m; d_m in mm (paper: 425)
  EXPECT_DOUBLE_EQ(r.g, 1.0 + 3.0 * (1.0 + 0.135 * 0.135 / (0.871 * 0.871)));  // D.3
}

TEST(InterceptRoot, AppendixDConditionForASlowRobot) {
  // μ < 1: a root exists iff g = 1 + (μ² − 1)·f ≥ 0 with f = 1 + (r_y² + r_z²)/u².
  const double u = 0.871, ry = 0.135;
  const double f = 1.0 + ry * ry / (u * u), mu_limit = std::sqrt(1.0 - 1.0 / f);
  const auto just_enough = intercept_root(mu_limit + 1e-6, u, ry, 0.0);
  EXPECT_TRUE(just_enough.r_m);
  EXPECT_GE(just_enough.g, 0.0);
  const auto too_slow = intercept_root(mu_limit - 1e-3, u, ry, 0.0);
  EXPECT_FALSE(too_slow.r_m);
  EXPECT_LT(too_slow.g, 0.0);
  EXPECT_NEAR(too_slow.f, f, 1e-12);
  EXPECT_THAT(too_slow.violated, HasSubstr("appendix D"));
  EXPECT_THAT(too_slow.violated, HasSubstr("g = 1 + (μ²−1)·f"));
}

TEST(InterceptRoot, NoCatchingUpWithAPartAlreadyPast) {
  const auto r = intercept_root(1.0, -0.1, 0.05, 0.0);
  EXPECT_FALSE(r.r_m);
  EXPECT_THAT(r.violated, HasSubstr("cannot catch up"));
  // A faster robot can.
  EXPECT_TRUE(intercept_root(1.5, -0.1, 0.05, 0.0).r_m);
}
