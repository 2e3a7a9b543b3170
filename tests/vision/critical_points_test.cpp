// Critical points (appendix I.4): found on the library's outlines, fitted and intersected as
// (I.1)–(I.10) prescribe.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "support.hpp"
#include "workcell/vision/critical_points.hpp"

namespace workcell::vision {
namespace {

using test::library;

// Whether `points` holds one critical point at `where` (part frame), and of which kinds.
::testing::AssertionResult has_point(const std::vector<CriticalPoint>& points, const Vec2& where, CurveKind first,
                                     CurveKind second, bool physical) {
  for (const auto& p : points) {
    if ((p.position_mm - where).norm() > 1e-6) continue;
    const bool kinds =
        (p.first.kind == first && p.second.kind == second) || (p.first.kind == second && p.second.kind == first);
    if (kinds && p.physical == physical) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "the point at " << where.transpose() << " has other kinds";
  }
  return ::testing::AssertionFailure() << "no critical point at " << where.transpose();
}

TEST(CriticalPoints, TheRectanglesCornersAreFourPhysicalPointsOfTwoLines) {
  const auto points = find_critical_points(library().get("rectangle"));
  ASSERT_EQ(points.size(), 4u);
  for (double x : {-40.0, 40.0})
    for (double y : {-20.0, 20.0}) EXPECT_TRUE(has_point(points, {x, y}, CurveKind::line, CurveKind::line, true));
}

TEST(CriticalPoints, TheKeywayMeetsTheDiscAsALineAndAPolynomial) {
  const Part& disc = library().get("keyed-disc");
  const auto points = find_critical_points(disc);
  ASSERT_EQ(points.size(), 4u);
  const Vec2 o = disc.drawing_origin();  // the drawing's (0, 0) in the part frame
  // The keyway's sides x = ±8 meet the rim r = 35 at y = √(35² − 8²), within the chords' error.
  const double rim_y = std::sqrt(35.0 * 35.0 - 64.0);
  for (double x : {-8.0, 8.0}) {
    EXPECT_TRUE(has_point(points, o + Vec2(x, 23), CurveKind::line, CurveKind::line, true));
    const auto it = std::find_if(points.begin(), points.end(), [&](const CriticalPoint& p) {
      return (p.position_mm - (o + Vec2(x, rim_y))).norm() < 0.05;
    });
    ASSERT_NE(it, points.end()) << x;
    EXPECT_NE(it->first.kind, it->second.kind);
  }
}

TEST(CriticalPoints, TangentJoinsAndSmoothOutlinesHaveNone) {
  // The slotted link's sides run into its round ends tangentially; a plain disc has no corner.
  EXPECT_TRUE(find_critical_points(library().get("slotted-link")).empty());
  const Part disc("disc", 360, 4, {Outline::circle({0, 0}, 30)});
  EXPECT_TRUE(find_critical_points(disc).empty());
}

TEST(CriticalPoints, AChamferLeavesAVirtualPointWhereItsSidesWouldMeet) {
  // 80 × 40 with 3 mm chamfers: the sides' extensions meet at the sharp rectangle's corners (fig. I.2b).
  const Part chamfered("chamfered", 180, 4,
                       {test::polygon({-37, -20, 37, -20, 40, -17, 40, 17, 37, 20, -37, 20, -40, 17, -40, -17})});
  const auto points = find_critical_points(chamfered);
  ASSERT_EQ(points.size(), 4u);
  for (double x : {-40.0, 40.0})
    for (double y : {-20.0, 20.0}) EXPECT_TRUE(has_point(points, {x, y}, CurveKind::line, CurveKind::line, false));
}

TEST(CriticalPoints, EveryLibraryPartWithCornersHasAtLeastTwo) {
  for (const auto& part : library().parts()) {
    const auto n = find_critical_points(part).size();
    if (part.name() == "slotted-link" || part.name() == "plate-with-hole") continue;
    EXPECT_GE(n, 2u) << part.name();
  }
  // The plate's four corners; its hole has none.
  EXPECT_EQ(find_critical_points(library().get("plate-with-hole")).size(), 4u);
}

TEST(FitCurve, ALineThroughItsPointsIsExact) {
  // (I.2): y = 0.3·x − 2 sampled at 20 points.
  std::vector<Vec2> p;
  for (int i = 0; i < 20; ++i) p.emplace_back(i * 0.7 - 5, 0.3 * (i * 0.7 - 5) - 2);
  const auto fit = fit_curve(CurveKind::line, p);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->c[0], -2, 1e-12);
  EXPECT_NEAR(fit->c[1], 0.3, 1e-12);
  EXPECT_EQ(fit->c[2], 0.0);
  EXPECT_LT(fit->rms_mm, 1e-12);
}

TEST(FitCurve, APolynomialMatchesTheNormalEquationsOfI6) {
  // Noisy points about y = 1 + 0.5x − 0.02x²: QR and the normal equations (I.6) give one answer.
  std::vector<Vec2> p;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.1);
  for (int i = 0; i < 40; ++i) {
    const double x = i * 0.5 - 10;
    p.emplace_back(x, 1 + 0.5 * x - 0.02 * x * x + noise(rng));
  }
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const auto& q : p)
    for (int j = 0; j < 3; ++j) {
      rhs[j] += q.y() * std::pow(q.x(), j);
      for (int k = 0; k < 3; ++k) m(j, k) += std::pow(q.x(), j + k);
    }
  const Eigen::Vector3d normal = m.ldlt().solve(rhs);
  const auto fit = fit_curve(CurveKind::polynomial, p);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->c - normal).norm(), 1e-9);
  EXPECT_NEAR(fit->rms_mm, 0.1, 0.03);
  EXPECT_FALSE(fit_curve(CurveKind::polynomial, std::vector<Vec2>{{0, 0}, {1, 1}}));  // too few
  EXPECT_FALSE(fit_curve(CurveKind::line, std::vector<Vec2>{{1, 0}, {1, 2}}));        // not spread along x
}

TEST(Intersect, TwoLinesMeetAsI3) {
  CurveFit a, b;
  a.c = {1, 2, 0};   // y = 2x + 1
  b.c = {4, -1, 0};  // y = −x + 4
  const auto p = intersect(a, b, 0);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), (4.0 - 1.0) / (2.0 + 1.0), 1e-12);  // (b0 − a0)/(a1 − b1)
  EXPECT_NEAR(p->y(), 3, 1e-12);
  b.c = {5, 2, 0};  // parallel
  EXPECT_FALSE(intersect(a, b, 0));
}

TEST(Intersect, OfTwoRootsTheOneNearerThePredictionIsChosen) {
  // (I.8): y = x² and y = 2x + 3 − 0·x², i.e. (I.10), meet at x = −1 and x = 3.
  CurveFit parabola, line;
  parabola.c = {0, 0, 1};
  line.c = {3, 2, 0};
  EXPECT_NEAR(intersect(parabola, line, -2)->x(), -1, 1e-12);
  EXPECT_NEAR(intersect(parabola, line, 2)->x(), 3, 1e-12);
  EXPECT_NEAR(intersect(line, parabola, 2)->y(), 9, 1e-12);
  // Two polynomials: x² − (0.5x² + x + 1.5) = 0.5(x − 3)(x + 1).
  CurveFit other;
  other.c = {1.5, 1, 0.5};
  EXPECT_NEAR(intersect(parabola, other, 0)->x(), -1, 1e-12);
  // No real root: y = x² and y = −1.
  line.c = {-1, 0, 0};
  EXPECT_FALSE(intersect(parabola, line, 0));
}

}  // namespace
}  // namespace workcell::vision
