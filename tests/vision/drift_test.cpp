// The drift estimate of appendix I.5 from the wrist camera's secondary image, and its refusals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "support.hpp"
#include "workcell/vision/drift.hpp"

namespace workcell::vision {
namespace {

using test::library;
constexpr double kDeg = std::numbers::pi / 180;

// A part whose primary pose is known, the window aimed at its calibrating position M.
struct Scene {
  const Part& part;
  WristCameraConfig config{};
  DriftSettings settings{};
  PlanePose primary{{480.0, 30.0}, 30 * kDeg};
  // The part drifted by (dx, dy, dθ) from the primary pose, seen and measured.
  DriftEstimate measure(const Part& seen, double dx, double dy, double dtheta) const {
    const DriftEstimator estimator(part, config, settings);
    WristCamera camera(config);
    const PlanePose truth{primary.position_mm + Vec2(dx, dy), primary.theta_rad + dtheta};
    const PlanePose aim = estimator.aiming_effector(primary);
    camera.take(seen, truth, aim, 7);
    return estimator.estimate(primary, aim, camera.boundary_points(aim));
  }
};

TEST(Drift, WristCameraWindowFollowsTheEffectorAndItsOffset) {
  WristCameraConfig c;
  const PlanePose effector{{100, 50}, 90 * kDeg};
  const PlanePose w = c.window(effector);
  // r_w = (0, 60) in the effector frame, turned by 90°: (−60, 0).
  EXPECT_NEAR(w.position_mm.x(), 40, 1e-12);
  EXPECT_NEAR(w.position_mm.y(), 50, 1e-12);
  const PlanePose back = c.effector_aiming_at(w.position_mm, effector.theta_rad);
  EXPECT_NEAR((back.position_mm - effector.position_mm).norm(), 0, 1e-12);
  // The window's centre is the image's centre; its columns run along the camera's x axis.
  EXPECT_NEAR((c.to_image(w, w.position_mm) - Vec2(128, 64)).norm(), 0, 1e-12);
  const Vec2 step = c.to_image(w, w.position_mm + Vec2(0, 5)) - Vec2(128, 64);  // camera +x is cell +y
  EXPECT_NEAR(step.x(), 10, 1e-9);
  EXPECT_NEAR(step.y(), 0, 1e-9);
  EXPECT_NEAR((c.to_plane(w, c.to_image(w, {12, -7})) - Vec2(12, -7)).norm(), 0, 1e-12);
}

TEST(Drift, TheRectangleIsMeasuredThroughItsFourCorners) {
  Scene s{library().get("rectangle")};
  const DriftEstimator estimator(s.part, s.config);
  ASSERT_TRUE(estimator.plan());
  EXPECT_EQ(estimator.plan()->points.size(), 4u);
  const auto none = s.measure(s.part, 0, 0, 0);
  ASSERT_TRUE(none.ok()) << describe(none.refusal);
  EXPECT_LT(none.translation_mm.norm(), 0.15);
  EXPECT_LT(std::abs(none.rotation_rad), 0.05 * kDeg);
}

TEST(Drift, TranslationAndRotationDriftsAreFoundWithinAFractionOfAPixel) {
  Scene s{library().get("rectangle")};
  const double cases[][3] = {{6, 6, 0}, {-4, 2.5, 0}, {-6, -6, 0}, {0, 0, 6}, {0, 0, -4}, {3, -2, 3}, {-2, 5, -5}};
  for (const auto& c : cases) {
    const auto e = s.measure(s.part, c[0], c[1], c[2] * kDeg);
    ASSERT_TRUE(e.ok()) << describe(e.refusal) << " at " << c[0] << ", " << c[1] << ", " << c[2];
    EXPECT_NEAR(e.translation_mm.x(), c[0], 0.3) << c[0] << ", " << c[1] << ", " << c[2];
    EXPECT_NEAR(e.translation_mm.y(), c[1], 0.3) << c[0] << ", " << c[1] << ", " << c[2];
    EXPECT_NEAR(e.rotation_rad / kDeg, c[2], 0.15) << c[0] << ", " << c[1] << ", " << c[2];
    // (I.25): the workpiece-frame drift turned by θ is the plane-frame one.
    const Vec2 turned = Eigen::Rotation2Dd(s.primary.theta_rad) * e.workpiece_translation_mm;
    EXPECT_NEAR((turned - e.translation_mm).norm(), 0, 1e-12);
  }
}

TEST(Drift, ANegativeRotationKeepsItsSign) {
  // The arccos difference of (I.23) gives |Δθ|; atan2 keeps the sign.
  Scene s{library().get("rectangle")};
  const auto e = s.measure(s.part, 0, 0, -2 * kDeg);
  ASSERT_TRUE(e.ok());
  EXPECT_NEAR(e.rotation_rad / kDeg, -2, 0.15);
}

TEST(Drift, PartsWithCurvedCriticalPointsAreMeasuredToo) {
  for (const char* name : {"keyed-disc", "l-bracket", "t-piece", "plate-with-hole"}) {
    Scene s{library().get(name)};
    const auto e = s.measure(s.part, 2.5, -3, 3 * kDeg);
    ASSERT_TRUE(e.ok()) << name << ": " << describe(e.refusal);
    EXPECT_NEAR(e.translation_mm.x(), 2.5, 0.4) << name;
    EXPECT_NEAR(e.translation_mm.y(), -3, 0.4) << name;
    EXPECT_NEAR(e.rotation_rad / kDeg, 3, 0.3) << name;
  }
}

TEST(Drift, CompensationTakesTheAimingEffectorToTheDriftedCentroid) {
  Scene s{library().get("rectangle")};
  const auto e = s.measure(s.part, 4, -2, 2 * kDeg);
  ASSERT_TRUE(e.ok());
  const DriftEstimator estimator(s.part, s.config);
  const PlanePose move = compensation(estimator.aiming_effector(s.primary), s.primary, e);
  // (I.13): r'_e = −r_w − r_p + Δr_r, r_p and r_w turned by θ.
  const Eigen::Rotation2Dd r(s.primary.theta_rad);
  const Vec2 expected = -(r * estimator.plan()->calibrating_point_mm) + r * s.config.offset_mm + e.translation_mm;
  EXPECT_NEAR((move.position_mm - expected).norm(), 0, 1e-9);
  EXPECT_NEAR(move.theta_rad, e.rotation_rad, 1e-12);
}

TEST(DriftRefusal, APartWithoutCriticalPointsCannotBeMeasured) {
  const DriftEstimator estimator(library().get("slotted-link"), WristCameraConfig{});
  EXPECT_FALSE(estimator.plan());
  const auto e = estimator.estimate({}, {}, {});
  EXPECT_EQ(e.refusal.code, DriftRefusal::Code::too_few_critical_points);
  EXPECT_EQ(describe(e.refusal), "the window cannot hold two of the part's critical points");
}

TEST(DriftRefusal, CriticalPointsOutsideTheWindowAreRefused) {
  const Part& part = library().get("rectangle");
  const WristCameraConfig config;
  const DriftEstimator estimator(part, config);
  const PlanePose primary{{480, 30}, 0.3};
  WristCamera camera(config);
  PlanePose away = estimator.aiming_effector(primary);
  away.position_mm += Vec2(45, 0);
  camera.take(part, primary, away, 1);
  const auto e = estimator.estimate(primary, away, camera.boundary_points(away));
  EXPECT_EQ(e.refusal.code, DriftRefusal::Code::outside_window);
  EXPECT_THAT(describe(e.refusal), ::testing::HasSubstr("outside the wrist camera's window"));
}

TEST(DriftRefusal, TooFewBoundaryPointsForAFitAreRefused) {
  Scene s{library().get("rectangle")};
  s.settings.min_points = 1000;
  const auto e = s.measure(s.part, 0, 0, 0);
  EXPECT_EQ(e.refusal.code, DriftRefusal::Code::too_few_points);
  EXPECT_EQ(e.refusal.limit, 1000);
}

TEST(DriftRefusal, FitsThatAreNotTheirPiecesAreRefused) {
  Scene s{library().get("rectangle")};
  // Heavy noise: the boundary points scatter about the edges.
  s.config.render.noise_probability = 0.05;
  const auto e = s.measure(s.part, 0, 0, 0);
  EXPECT_EQ(e.refusal.code, DriftRefusal::Code::poor_fit);
  EXPECT_GT(e.refusal.value, e.refusal.limit);
}

TEST(DriftRefusal, CriticalPointsThatDisagreeWithThePartsShapeAreRefused) {
  // The secondary image shows a rectangle 4 mm longer than the library's: each end's corners are found
  // 2 mm from where any rigid drift of the library's rectangle can put them.
  Scene s{library().get("rectangle")};
  const Part longer("longer", 180, 4, {test::polygon({0, 0, 84, 0, 84, 40, 0, 40})});
  s.settings.band_mm = 3.0;
  const auto e = s.measure(longer, 0, 0, 0);
  EXPECT_EQ(e.refusal.code, DriftRefusal::Code::fits_disagree);
  EXPECT_NEAR(e.refusal.value, 2.0, 0.3);
}

}  // namespace
}  // namespace workcell::vision
