// The camera station: frames, incremental analysis, belt-frame conversion with parallax and blur,
// frame timing and the modelled processing time.
#include <gtest/gtest.h>

#include <numbers>

#include "support.hpp"
#include "workcell/vision/analysis.hpp"
#include "workcell/vision/station.hpp"

namespace workcell::vision {
namespace {

using test::library;
constexpr double kDeg = std::numbers::pi / 180;

TEST(Station, FrameByFrameAnalysisEqualsTheWholeConcatenatedImage) {
  const StationConfig config;
  CameraStation station(config, library());
  Analyzer whole(library(), {128, 64, Vec2(config.camera.mm_per_px_across(), config.camera.mm_per_px_along())},
                 config.analysis, config.camera.height_mm);
  std::mt19937_64 rng(4);
  for (std::size_t p = 0; p < library().parts().size(); ++p) {
    const auto r = station.observe(p, test::random_pose(library().parts()[p], config.camera, rng), 150, 1, true);
    ASSERT_EQ(r.image.height(), 64 * r.frames);
    const Analysis a = whole.analyze(r.image);
    ASSERT_EQ(a.parts.size(), r.parts.size());
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      EXPECT_EQ(a.parts[i].blob, r.parts[i].image.blob);
      EXPECT_EQ(a.parts[i].identity, r.parts[i].identity);
      EXPECT_EQ(a.parts[i].centroid_mm, r.parts[i].image.centroid_mm);
      EXPECT_EQ(a.parts[i].theta_rad, r.parts[i].image.theta_rad);
      EXPECT_EQ(a.parts[i].moments.xx, r.parts[i].image.moments.xx);
    }
  }
}

TEST(Station, TakesFramesUntilTheSilhouetteIsComplete) {
  CameraStation station(StationConfig{}, library());
  // The rectangle lengthwise (80 mm) with its leading edge 3 mm inside the first frame: the second
  // frame completes it.
  const auto two = station.observe("rectangle", {23 - 43, 0, 0}, 150, 1);
  EXPECT_EQ(two.frames, 2);
  // Across the belt it is 40 mm long and fits the first frame alone.
  const auto one = station.observe("rectangle", {0, 0, std::numbers::pi / 2}, 150, 1);
  EXPECT_EQ(one.frames, 1);
  ASSERT_EQ(two.area_fraction.size(), 2u);
  ASSERT_NE(two.best(), nullptr);
  // A_s sums to the silhouette's share of one frame.
  const double frame_mm2 = 265.0 * 46.0;
  EXPECT_NEAR((two.area_fraction[0] + two.area_fraction[1]) * frame_mm2, two.best()->image.area_mm2, 1e-9);
}

TEST(Station, FrameTimingFollowsTheThesis) {
  const FrameTiming idetix = frame_timing(CameraConfig::idetix(), 150);
  const FrameTiming micron = frame_timing(CameraConfig::micron_eye(), 150);
  EXPECT_DOUBLE_EQ(idetix.acquisition_ms, 14);
  EXPECT_DOUBLE_EQ(micron.acquisition_ms, 75);
  EXPECT_NEAR(idetix.processing_window_ms, 46.0 / 150 * 1000 - 14, 1e-9);
  // "61 msec more for the image processing analysis per frame".
  EXPECT_NEAR(idetix.processing_window_ms - micron.processing_window_ms, 61, 1e-9);
}

TEST(Station, ModelledProcessingTimeIsTheThesisHostsAndDeterministic) {
  const StationConfig config;
  CameraStation station(config, library());
  const auto r = station.observe("l-bracket", {-25, 30, 0.8}, 150, 1);
  const auto again = station.observe("l-bracket", {-25, 30, 0.8}, 150, 1);
  ASSERT_NE(r.best(), nullptr);
  double expected = 0;
  for (double a : r.area_fraction) expected += 86 * a + 26.2;
  // Table 2.1's model: 72 entries (5° over the full turn) on 4 parameters.
  expected += 72 * (0.0282 + 4 * 0.0837);
  EXPECT_NEAR(r.modelled_processing_ms, expected, 1e-9);
  EXPECT_EQ(r.modelled_processing_ms, again.modelled_processing_ms);
  EXPECT_EQ(r.modelled_ready_ms, again.modelled_ready_ms);
  // Processing keeps up with the frames at 150 mm/s (t_pr < t_if), so the result is ready one
  // acquisition and one processing time after the last frame's trigger, plus matching.
  const double period = 46.0 / 150 * 1000;
  const double last = 86 * r.area_fraction.back() + 26.2;
  EXPECT_NEAR(r.modelled_ready_ms, (r.frames - 1) * period + 14 + last + 72 * (0.0282 + 4 * 0.0837), 1e-9);
  EXPECT_GT(r.measured_analysis_ms, 0);
}

TEST(Station, MatchingTimeModelAgainstTable2_1) {
  const TimingModel m;
  // Thesis Table 2.1 (entries for 18, 36 and 360 table rows; 1 … 4 parameters), in ms.
  const int entries[] = {18, 36, 360};
  const double thesis[3][4] = {{1, 1, 1, 2}, {6, 8, 12, 15}, {40, 70, 102, 130}};
  for (int r = 0; r < 3; ++r)
    for (int n = 1; n <= 4; ++n) {
      const double model = m.match_ms(entries[r], n);
      std::printf("Table 2.1: %3d entries, %d parameters: thesis %5.0f ms, model %6.1f ms\n", entries[r], n,
                  thesis[r][n - 1], model);
      // The fit is dominated by the large table, where it is close; the small ones carry fixed costs.
      // The fit follows the 360-entry row closely and the 36-entry one roughly; the 18-entry row's
      // 1–2 ms sit below the model's per-entry costs (and near the resolution of a PC timer of the day).
      if (r > 0) {
        EXPECT_NEAR(model, thesis[r][n - 1], (r == 2 ? 0.05 : 0.35) * thesis[r][n - 1]);
      }
    }
}

// A thick part under a low camera: its top face is magnified (here by 7 %) about the frame's axis,
// which the station removes; without the correction the error would be several millimetres.
TEST(Station, ParallaxOfThePartsTopFaceIsCorrected) {
  std::vector<Part> parts;
  parts.emplace_back("block", 180, 30, std::vector<Outline>{test::polygon({0, 0, 36, 0, 36, 60, 0, 60})});
  StationConfig config;
  config.camera.height_mm = 450;
  CameraStation station(config, PartsLibrary(parts));
  const double k = config.camera.magnification(30);
  // Within one frame (36 mm along the belt, magnified to 38.6 mm).
  for (const BeltPose pose : {BeltPose{-1, 80, 0}, BeltPose{-2, -90, std::numbers::pi}, BeltPose{-1, 0, 0}}) {
    const auto r = station.observe("block", pose, 150, 1);
    ASSERT_EQ(r.frames, 1);
    ASSERT_NE(r.best(), nullptr);
    const auto& s = *r.best();
    EXPECT_EQ(s.identity, "block");
    EXPECT_NEAR(s.along_mm, pose.along_mm, 0.5);
    EXPECT_NEAR(s.lateral_mm, pose.lateral_mm, 0.5);
    EXPECT_NEAR(s.area_mm2, 2160, 0.02 * 2160);
    EXPECT_NEAR(s.image.area_mm2, 2160 * k * k, 0.02 * 2160 * k * k);
    // The uncorrected lateral position errs by (k − 1) of it.
    if (std::abs(pose.lateral_mm) > 50) {
      EXPECT_GT(std::abs(config.camera.image_to_belt(s.image.centroid_mm).y() - pose.lateral_mm), 5.0);
    }
  }
  // Across frames each frame magnifies about its own axis: corrected too (the top face loses a
  // strip 46·(1 − 1/k) mm wide at each seam, which no frame sees).
  CameraStation high(
      [] {
        StationConfig c;
        c.camera.height_mm = 1500;
        return c;
      }(),
      PartsLibrary(parts));
  const auto r = high.observe("block", {-20, 60, std::numbers::pi / 2}, 150, 1);
  ASSERT_EQ(r.frames, 2);
  ASSERT_NE(r.best(), nullptr);
  EXPECT_EQ(r.best()->identity, "block");
  EXPECT_NEAR(r.best()->along_mm, -20, 0.5);
  EXPECT_NEAR(r.best()->lateral_mm, 60, 0.5);
}

TEST(Station, CameraMappingWithParallax) {
  CameraConfig camera;
  camera.height_mm = 600;
  camera.axis_lateral_mm = 12;
  for (const double h : {0.0, 5.0, 40.0})
    for (const Vec2& belt : {Vec2(10, 30), Vec2(-40, -100), Vec2(-95, 0), Vec2(-140, 60)}) {
      const Vec2 image = camera.belt_to_image(belt, h);
      EXPECT_NEAR((camera.image_to_belt(image, h) - belt).norm(), 0, 1e-9) << h;
      // Seen by the frame whose axis was nearest: its rows, and magnified about that axis.
      const double frame = std::round(-belt.x() / 46);
      EXPECT_EQ(std::floor(image.y() / 46), frame);
      EXPECT_NEAR(image.x() - 265.0 / 2, -(belt.y() - 12) * camera.magnification(h), 1e-9);
    }
  // On the belt plane the mapping is the plain one of camera.hpp.
  EXPECT_NEAR((camera.belt_to_image(Vec2(-50, 20)) - Vec2(12 + 132.5 - 20, 23 + 50)).norm(), 0, 1e-12);

  // The renderer puts a thick part's silhouette where the mapping says (mid-exposure).
  std::vector<Part> parts;
  parts.emplace_back("block", 180, 30, std::vector<Outline>{test::polygon({0, 0, 30, 0, 30, 30, 0, 30})});
  StationConfig config;
  config.camera = camera;
  CameraStation station(config, PartsLibrary(parts));
  const auto r = station.observe("block", {-5, 70, 0.2}, 150, 1);
  ASSERT_NE(r.best(), nullptr);
  const Vec2 expected = camera.belt_to_image(Vec2(-5 + 150 * 0.008 / 2, 70), 30);
  EXPECT_NEAR((r.best()->image.centroid_mm - expected).norm(), 0, 0.3);
}

TEST(Station, ExposureBlurIsReferredBackToTheTrigger) {
  CameraStation station(StationConfig{}, library());
  for (const double speed : {50.0, 150.0, 400.0}) {
    const auto r = station.observe("slotted-link", {-30, 10, 0.4}, speed, 1);
    ASSERT_NE(r.best(), nullptr) << speed;
    EXPECT_NEAR(r.best()->along_mm, -30, 0.3) << speed;
    // The silhouette itself sits half the exposure's travel downstream.
    const double image_along = CameraConfig{}.image_to_belt(r.best()->image.centroid_mm).x();
    EXPECT_NEAR(image_along - (-30), speed * 0.008 / 2, 0.3) << speed;
  }
}

TEST(Station, BeltFrameConventions) {
  CameraStation station(StationConfig{}, library());
  // The L-bracket's long leg along its x axis: at θ = 0 it lies along the belt, downstream.
  const auto r = station.observe("l-bracket", {-30, 20, 0}, 150, 1);
  ASSERT_NE(r.best(), nullptr);
  const auto& s = *r.best();
  EXPECT_NEAR(std::remainder(s.theta_rad, 2 * std::numbers::pi), 0, 1 * kDeg);
  // In the image, rows grow upstream: the part's x axis points up (image angle −90° ≡ 270°).
  EXPECT_NEAR(s.image.theta_rad, 270 * kDeg, 1 * kDeg);
  // Left of the belt (+lateral) is toward the first column.
  EXPECT_LT(s.image.centroid_mm.x(), 265.0 / 2);
  EXPECT_NEAR(s.lateral_mm, 20, 2.07 / 2);  // edges along the columns: up to half a column off
  // A quarter turn toward the left of the flow.
  const auto q = station.observe("l-bracket", {-30, 20, std::numbers::pi / 2}, 150, 1);
  ASSERT_NE(q.best(), nullptr);
  EXPECT_NEAR(q.best()->theta_rad, 90 * kDeg, 1 * kDeg);
  EXPECT_NEAR(q.best()->image.theta_rad, 180 * kDeg, 1 * kDeg);
}

TEST(Station, LookUpTableMethodThroughTheStation) {
  StationConfig config;
  config.analysis.method = Method::lut;
  CameraStation station(config, library());
  const auto r = station.observe("slotted-link", {-30, 10, 0.4}, 150, 1);
  ASSERT_NE(r.best(), nullptr);
  const auto& s = *r.best();
  EXPECT_EQ(s.identity, "slotted-link");
  const ParameterTable table(library().get("slotted-link"),
                             Vec2(config.camera.mm_per_px_across(), config.camera.mm_per_px_along()), 5 * kDeg,
                             config.camera.magnification(4));
  EXPECT_DOUBLE_EQ(s.image.theta_rad, wrap_angle(table.match(s.image.parameters, 4).theta_rad, std::numbers::pi));
  EXPECT_NEAR(std::remainder(s.theta_rad - 0.4, std::numbers::pi), 0, 5 * kDeg);
}

TEST(Station, BadInputIsRefusedWithAReason) {
  CameraStation station(StationConfig{}, library());
  EXPECT_THROW(station.observe("sprocket", {}, 150, 1), std::invalid_argument);
  EXPECT_THROW(station.observe("rectangle", {}, 0, 1), std::invalid_argument);
  EXPECT_THROW(station.observe("rectangle", {NAN, 0, 0}, 150, 1), std::invalid_argument);
  StationConfig bad;
  bad.camera.max_frames = 0;
  EXPECT_THROW(CameraStation(bad, library()), std::invalid_argument);
  bad = StationConfig{};
  bad.analysis.lut_resolution_deg = 20;
  EXPECT_THROW(CameraStation(bad, library()), std::invalid_argument);
}

}  // namespace
}  // namespace workcell::vision
