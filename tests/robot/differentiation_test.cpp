// Appendix F: the 5-point formula is exact for polynomials up to degree 4, the 2-point formula at the
// ends for straight lines; accelerations apply the same rule to the velocities.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "workcell/robot/differentiation.hpp"

namespace workcell::robot {
namespace {

constexpr double kPeriod = 0.0288;

std::vector<Joints> sample(const std::function<double(double, int)>& f, std::size_t n) {
  std::vector<Joints> p(n);
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < kJoints; ++j) p[k][j] = f(static_cast<double>(k) * kPeriod, j);
  return p;
}

// Every sample's velocity and acceleration.
struct Derivatives {
  std::vector<Joints> velocity, acceleration;
};
Derivatives differentiate(const std::vector<Joints>& p, double period) {
  Derivatives d;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto dk = differentiate_at(p, k, period);
    d.velocity.push_back(dk.velocity);
    d.acceleration.push_back(dk.acceleration);
  }
  return d;
}

TEST(Differentiation, FivePointFormulaIsExactForQuartics) {
  const auto p = [](double t, int j) {
    return 0.3 - j * t + (0.5 + j) * t * t - 2.0 * t * t * t + (1.5 - 0.2 * j) * std::pow(t, 4);
  };
  const auto v = [](double t, int j) { return -j + 2 * (0.5 + j) * t - 6.0 * t * t + 4 * (1.5 - 0.2 * j) * t * t * t; };
  const auto a = [](double t, int j) { return 2 * (0.5 + j) - 12.0 * t + 12 * (1.5 - 0.2 * j) * t * t; };
  const std::size_t n = 20;
  const Derivatives d = differentiate(sample(p, n), kPeriod);
  ASSERT_EQ(d.velocity.size(), n);
  for (std::size_t k = 2; k + 2 < n; ++k)
    for (int j = 0; j < kJoints; ++j) EXPECT_NEAR(d.velocity[k][j], v(static_cast<double>(k) * kPeriod, j), 1e-9);
  // Accelerations need exact velocities at k-2 .. k+2.
  for (std::size_t k = 4; k + 4 < n; ++k)
    for (int j = 0; j < kJoints; ++j) EXPECT_NEAR(d.acceleration[k][j], a(static_cast<double>(k) * kPeriod, j), 1e-7);
  // At the start it is the 2-point formula, which is not exact for a quartic.
  EXPECT_GT(std::abs(d.velocity[1][3] - v(kPeriod, 3)), 1e-3);
}

TEST(Differentiation, FivePointFormulaIsNotExactBeyondDegreeFour) {
  const std::vector<double> p = [] {
    std::vector<double> s;
    for (int k = 0; k < 10; ++k) s.push_back(std::pow(k * kPeriod, 5));
    return s;
  }();
  const std::vector<double> v = derivative(p, kPeriod);
  const double t = 5 * kPeriod;
  EXPECT_GT(std::abs(v[5] - 5 * std::pow(t, 4)), 1e-9);
  EXPECT_LT(std::abs(v[5] - 5 * std::pow(t, 4)), 1e-3);
}

TEST(Differentiation, TwoPointFormulaAtTheEndsIsExactForStraightLines) {
  const auto p = [](double t, int j) { return 1.0 + (j - 2.5) * t; };
  const Derivatives d = differentiate(sample(p, 7), kPeriod);
  for (std::size_t k = 0; k < 7; ++k)
    for (int j = 0; j < kJoints; ++j) {
      EXPECT_NEAR(d.velocity[k][j], j - 2.5, 1e-12);
      EXPECT_NEAR(d.acceleration[k][j], 0.0, 1e-9);
    }
  // (F.3) backward difference at k = 1 and at the end: check on a parabola, where it is off by the
  // curvature term.
  const std::vector<double> q{0.0, 1.0, 4.0, 9.0, 16.0, 25.0};
  const std::vector<double> v = derivative(q, 1.0);
  EXPECT_DOUBLE_EQ(v[0], 1.0);  // forward at the first sample
  EXPECT_DOUBLE_EQ(v[1], 1.0);  // (1 - 0) / 1
  EXPECT_DOUBLE_EQ(v[2], 4.0);  // 5-point: exact 2t
  EXPECT_DOUBLE_EQ(v[3], 6.0);
  EXPECT_DOUBLE_EQ(v[4], 7.0);  // (16 - 9) / 1
  EXPECT_DOUBLE_EQ(v[5], 9.0);
}

TEST(Differentiation, RejectsTooFewSamplesOrABadPeriod) {
  EXPECT_THROW(derivative(std::vector<double>{1.0}, 0.1), std::invalid_argument);
  EXPECT_THROW(differentiate_at(std::vector<Joints>(1, Joints::Zero()), 0, 0.1), std::invalid_argument);
  EXPECT_THROW(derivative(std::vector<double>{1.0, 2.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace workcell::robot
