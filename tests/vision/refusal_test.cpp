// Each refusal happens, with its reason, and only when it should.
#include <gtest/gtest.h>

#include <numbers>

#include "support.hpp"
#include "workcell/vision/analysis.hpp"
#include "workcell/vision/render.hpp"
#include "workcell/vision/station.hpp"

namespace workcell::vision {
namespace {

using test::library;

bool refused_for(const StationResult& r, RefusalReason reason) {
  return std::any_of(r.refusals.begin(), r.refusals.end(), [&](const StationRefusal& f) { return f.reason == reason; });
}

TEST(Refusals, PartReachingTheSideOfTheWindow) {
  CameraStation station(StationConfig{}, library());
  const auto r = station.observe("rectangle", {-30, 132.5 - 15, 0}, 150, 1);
  EXPECT_TRUE(r.parts.empty());
  ASSERT_EQ(r.refusals.size(), 1u);
  EXPECT_EQ(r.refusals[0].reason, RefusalReason::touches_window_edge);
  EXPECT_NE(r.refusals[0].detail.find("left or right"), std::string::npos);
}

TEST(Refusals, PartAlreadyPastTheTopOfTheFirstFrame) {
  CameraStation station(StationConfig{}, library());
  const auto r = station.observe("rectangle", {20, 0, 0}, 150, 1);
  EXPECT_TRUE(r.parts.empty());
  ASSERT_EQ(r.refusals.size(), 1u);
  EXPECT_EQ(r.refusals[0].reason, RefusalReason::touches_window_edge);
  EXPECT_NE(r.refusals[0].detail.find("top"), std::string::npos);
}

TEST(Refusals, PartIncompleteWhenTheFramesRanOut) {
  StationConfig config;
  config.camera.max_frames = 2;  // 92 mm of belt: the rectangle lengthwise reaches 103 mm upstream
  CameraStation station(config, library());
  const auto r = station.observe("rectangle", {-40, 0, 0}, 150, 1);
  EXPECT_EQ(r.frames, 2);
  EXPECT_TRUE(r.parts.empty());
  ASSERT_EQ(r.refusals.size(), 1u);
  EXPECT_EQ(r.refusals[0].reason, RefusalReason::incomplete);

  config.camera.max_frames = 3;
  CameraStation enough(config, library());
  const auto ok = enough.observe("rectangle", {-40, 0, 0}, 150, 1);
  EXPECT_EQ(ok.frames, 3);
  ASSERT_NE(ok.best(), nullptr);
  EXPECT_EQ(ok.best()->identity, "rectangle");
}

TEST(Refusals, PartsTouchingOrOverlapping) {
  const Vec2 s(265.0 / 128, 46.0 / 64);
  Renderer renderer(RenderConfig{});
  Analyzer analyzer(library(), {128, 320, s}, AnalysisConfig{});
  auto scene = [&](const std::vector<std::pair<const char*, Vec2>>& parts, double turn) {
    BinaryImage image(128, 320), one(128, 320);
    for (const auto& [name, at] : parts) {
      renderer.render(library().get(name), image_placement(at, turn, s), 0, one);
      test::paint_over(image, one);
    }
    return analyzer.analyze(image);
  };
  // Two rectangles end to end with 3 mm of overlap; an L-bracket lying across a keyed disc.
  const auto touching = scene(
      {{"rectangle", {90, 40}}, {"rectangle", {167, 40}}, {"keyed-disc", {120, 150}}, {"l-bracket", {140, 160}}}, 0.0);
  EXPECT_TRUE(touching.parts.empty());
  ASSERT_EQ(touching.refusals.size(), 2u);
  for (const auto& f : touching.refusals) EXPECT_EQ(f.reason, RefusalReason::parts_touching) << f.detail;

  // Apart, the same parts are each found.
  const auto apart = scene(
      {{"rectangle", {60, 40}}, {"rectangle", {200, 40}}, {"keyed-disc", {60, 150}}, {"l-bracket", {200, 150}}}, 0.0);
  EXPECT_TRUE(apart.refusals.empty());
  ASSERT_EQ(apart.parts.size(), 4u);
  EXPECT_EQ(apart.parts[0].identity, "rectangle");
  EXPECT_EQ(apart.parts[1].identity, "rectangle");
  EXPECT_EQ(apart.parts[2].identity, "keyed-disc");
  EXPECT_EQ(apart.parts[3].identity, "l-bracket");
}

TEST(Refusals, ImageTooNoisy) {
  StationConfig config;
  config.render.noise_probability = 0.05;
  CameraStation station(config, library());
  const auto r = station.observe("t-piece", {-40, 10, 1}, 150, 3);
  EXPECT_TRUE(r.parts.empty());
  ASSERT_FALSE(r.refusals.empty());
  for (const auto& f : r.refusals) EXPECT_EQ(f.reason, RefusalReason::too_noisy);
}

TEST(Refusals, LightNoiseIsTolerated) {
  StationConfig config;
  config.render.noise_probability = 0.002;
  CameraStation station(config, library());
  std::mt19937_64 rng(11);
  int found = 0;
  for (std::size_t p = 0; p < library().parts().size(); ++p)
    for (int i = 0; i < 10; ++i) {
      const BeltPose pose = test::random_pose(library().parts()[p], config.camera, rng);
      const auto r = station.observe(p, pose, 150, static_cast<std::uint64_t>(i));
      const auto* s = r.best();
      ASSERT_NE(s, nullptr) << (r.refusals.empty() ? "" : r.refusals.front().detail);
      if (s->part_index != static_cast<int>(p)) continue;
      ++found;
      EXPECT_NEAR(s->along_mm, pose.along_mm, 1.0);
      EXPECT_NEAR(s->lateral_mm, pose.lateral_mm, 1.0);
      EXPECT_NEAR(std::remainder(s->theta_rad - pose.theta_rad, s->symmetry_rad), 0, 2 * std::numbers::pi / 180);
    }
  EXPECT_GE(found, 69);
}

TEST(Refusals, NothingButSpecks) {
  Analyzer analyzer(library(), {128, 64, Vec2(265.0 / 128, 46.0 / 64)}, AnalysisConfig{});
  BinaryImage image(128, 64);
  image.set(40, 30, true);
  const auto r = analyzer.analyze(image);
  EXPECT_TRUE(r.parts.empty());
  ASSERT_EQ(r.refusals.size(), 1u);
  EXPECT_EQ(r.refusals[0].reason, RefusalReason::no_part);
}

TEST(Refusals, DarkBeltEdgesAreRefusedAndThePartStillFound) {
  StationConfig config;
  config.render.edge_falloff = 0.7;  // the lamps light the belt's middle: its edges fall below the threshold
  CameraStation station(config, library());
  const auto r = station.observe("slotted-link", {-30, 5, 0.3}, 150, 1);
  ASSERT_NE(r.best(), nullptr);
  EXPECT_EQ(r.best()->identity, "slotted-link");
  EXPECT_TRUE(refused_for(r, RefusalReason::touches_window_edge));
}

}  // namespace
}  // namespace workcell::vision
