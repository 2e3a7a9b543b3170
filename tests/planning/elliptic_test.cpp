// The elliptic integrals in Carlson's form against libstdc++'s std::ellint_2 and the closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "workcell/planning/ellipse.hpp"

namespace workcell::planning {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;
constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(Elliptic, CarlsonIntegralsHaveTheirClosedForms) {
  // DLMF 19.20.1, 19.20.18: R_F(x, x, x) = x^(−1/2), R_F(0, 1, 1) = π/2, R_D(x, x, x) = x^(−3/2).
  EXPECT_NEAR(carlson_rf(2.0, 2.0, 2.0), 1 / std::sqrt(2.0), 2 * kEps);
  EXPECT_NEAR(carlson_rf(0.0, 1.0, 1.0), kHalfPi, 4 * kEps);
  EXPECT_NEAR(carlson_rd(3.0, 3.0, 3.0), std::pow(3.0, -1.5), 2 * kEps);
  // Homogeneity: R_F(λx, λy, λz) = λ^(−1/2) R_F(x, y, z), R_D: λ^(−3/2).
  EXPECT_NEAR(carlson_rf(4 * 0.3, 4 * 0.7, 4 * 1.9), carlson_rf(0.3, 0.7, 1.9) / 2, 4 * kEps);
  EXPECT_NEAR(carlson_rd(4 * 0.3, 4 * 0.7, 4 * 1.9), carlson_rd(0.3, 0.7, 1.9) / 8, 4 * kEps);
}

TEST(Elliptic, LegendreEIsCorrectToAFewUnitsInTheLastPlace) {
  // E(φ | m = k²) to 20 digits (mpmath.ellipe at 30 digits, m = the double k·k). R_F − k²/3·R_D
  // cancels as k → 1 (at k = 0.99 the terms are 3.4 and 2.3 for 1.03): a few ulps there.
  struct Case {
    double k, phi, e;
  };
  const Case incomplete[] = {
      {0.0, 0.3, 0.2999999999999999889},
      {0.1, 1.0, 0.99863506736422123098},
      {0.38, 0.7504915783575616, 0.74130760667087636526},
      {0.5, 0.25, 0.24935555878761635039},
      {0.7, 1.2, 1.0852914338446993947},
      {0.9, 0.6, 0.57167943102965290337},
      {0.95, 1.5, 1.0804459081046752897},
      {0.99, 1.5707963267948966, 1.0284758090288040265},
      {0.999, 1.1, 0.89174319182020939755},
      {0.2, 1.5707963267948966, 1.5549685462425292204},
      {0.55, 1.43116998663535, 1.3274690243584677687},     // std::ellint_2: 34 ulps off
      {0.99, 1.2217304763960306, 0.94749840952688778616},  // std::ellint_2: 2,300 ulps off
  };
  for (const auto& c : incomplete) EXPECT_NEAR(legendre_e(c.k, c.phi), c.e, 8 * kEps * c.e) << c.k << " " << c.phi;
  const std::pair<double, double> complete[] = {{0.0, 1.5707963267948966192},
                                                {0.3, 1.534833464923249043},
                                                {0.6, 1.4180833944487242377},
                                                {0.9, 1.1716970527816141047},
                                                {0.99, 1.0284758090288040352}};
  for (const auto& [k, e] : complete) EXPECT_NEAR(legendre_e(k), e, 8 * kEps * e) << k;
  // The circle and the flat ellipse: E(φ | 0) = φ, E(φ | 1) = sin φ (where R_F and R_D diverge).
  EXPECT_NEAR(legendre_e(0.0, 1.2), 1.2, 2 * kEps);
  EXPECT_EQ(legendre_e(1.0, kHalfPi), 1.0);
  EXPECT_EQ(legendre_e(1.0), 1.0);
}

TEST(Elliptic, LegendreEAgreesWithTheStandardLibraryOverTheQuarter) {
  // libstdc++'s std::ellint_2 is itself off by up to 3e-13 relative below k = 1 (2,300 units in the
  // last place at k = 0.99, φ = 70°, against 7 here over the same grid, by 30-digit references),
  // and by 5e-13 at k = 1: agreement to 1e-12 is what can be asked of it.
  for (int i = 0; i <= 100; ++i) {
    const double k = i / 100.0;
    for (int j = 0; j <= 90; ++j) {
      const double phi = kHalfPi * j / 90.0, theirs = std::ellint_2(k, phi);
      ASSERT_NEAR(legendre_e(k, phi), theirs, 1e-12 * theirs) << "k " << k << " φ " << phi;
    }
    EXPECT_NEAR(legendre_e(k), std::comp_ellint_2(k), 1e-12) << k;
  }
}

}  // namespace
}  // namespace workcell::planning
