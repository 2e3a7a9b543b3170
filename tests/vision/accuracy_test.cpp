// Accuracy over many seeded random poses, noise-free with the nominal motion blur (8 ms at 150 mm/s):
// centroid, orientation by both methods, identity, and shapes that are not in the library.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numbers>

#include "support.hpp"
#include "workcell/vision/orientation.hpp"
#include "workcell/vision/station.hpp"

namespace workcell::vision {
namespace {

using test::library;

constexpr double kDeg = std::numbers::pi / 180;
constexpr int kPoses = 1000;

struct LutErrors {
  std::vector<double> deg;
  double median() {
    std::sort(deg.begin(), deg.end());
    return deg[deg.size() / 2];
  }
  double p90() {
    std::sort(deg.begin(), deg.end());
    return deg[deg.size() * 9 / 10];
  }
};

TEST(Accuracy, CentroidOrientationAndIdentityOverAThousandPosesPerPart) {
  const StationConfig config;  // noise-free, nominal blur, Idetix camera 1 m above the belt
  CameraStation station(config, library());
  const Vec2 px(config.camera.mm_per_px_across(), config.camera.mm_per_px_along());
  std::mt19937_64 rng(20240601);
  std::printf("%-18s %8s %8s %9s %9s %8s | thesis LUT 5°, P1…P4: %6s %6s %6s\n", "part", "u rms", "v rms", "θ rms",
              "θ max", "correct", "rms", "median", "p90");
  for (std::size_t p = 0; p < library().parts().size(); ++p) {
    const Part& part = library().parts()[p];
    const ParameterTable table(part, px, 5 * kDeg, config.camera.magnification(part.thickness_mm()));
    std::vector<double> du, dv, dtheta;
    LutErrors lut;
    int correct = 0;
    for (int i = 0; i < kPoses; ++i) {
      const BeltPose pose = test::random_pose(part, config.camera, rng);
      const auto r = station.observe(p, pose, 150.0, static_cast<std::uint64_t>(i));
      const StationSighting* s = r.best();
      ASSERT_NE(s, nullptr) << part.name() << " pose " << i
                            << " refused: " << (r.refusals.empty() ? "" : r.refusals.front().detail);
      if (s->part_index != static_cast<int>(p)) continue;
      ++correct;
      du.push_back(s->along_mm - pose.along_mm);
      dv.push_back(s->lateral_mm - pose.lateral_mm);
      dtheta.push_back(std::remainder(s->theta_rad - pose.theta_rad, part.symmetry_rad()));
      // The thesis's operational phase on the same silhouette: image angle → belt angle.
      const double lut_image = table.match(s->image.parameters, 4).theta_rad;
      lut.deg.push_back(
          std::abs(std::remainder(-std::numbers::pi / 2 - lut_image - pose.theta_rad, part.symmetry_rad())) / kDeg);
    }
    const double lut_rms = test::rms(lut.deg);
    double worst = 0;
    for (double d : dtheta) worst = std::max(worst, std::abs(d));
    std::printf("%-18s %6.3fmm %6.3fmm %7.3f° %7.3f° %7.1f%% | %27.1f° %5.1f° %5.1f°\n", part.name().c_str(),
                test::rms(du), test::rms(dv), test::rms(dtheta) / kDeg, worst / kDeg, 100.0 * correct / kPoses, lut_rms,
                lut.median(), lut.p90());
    EXPECT_GE(correct, kPoses * 995 / 1000) << part.name();
    EXPECT_LT(test::rms(du), 0.5) << part.name();
    EXPECT_LT(test::rms(dv), 0.5) << part.name();
    EXPECT_LT(test::rms(dtheta), 1.0 * kDeg) << part.name();
    if (part.name() == "keyed-disc") {
      // Its bounding rectangle hardly changes as it turns: the table has nothing to go on.
      EXPECT_GT(lut.median(), 10.0);
    } else {
      // Typically within the table's resolution, with the occasional gross mismatch (docs/vision.md).
      EXPECT_LT(lut.median(), 5.0) << part.name();
    }
  }
}

// The thesis's method at its three table resolutions and 1 … 4 parameters, all parts pooled.
TEST(Accuracy, LookUpTableErrorByResolutionAndParameters) {
  const StationConfig config;
  CameraStation station(config, library());
  const Vec2 px(config.camera.mm_per_px_across(), config.camera.mm_per_px_along());
  const double resolutions[] = {10, 5, 1};
  std::vector<std::vector<ParameterTable>> tables(3);
  for (int r = 0; r < 3; ++r)
    for (const auto& part : library().parts())
      tables[r].emplace_back(part, px, resolutions[r] * kDeg, config.camera.magnification(part.thickness_mm()));
  std::vector<double> err[3][4];
  std::mt19937_64 rng(77);
  for (std::size_t p = 0; p < library().parts().size(); ++p) {
    const Part& part = library().parts()[p];
    for (int i = 0; i < 150; ++i) {
      const BeltPose pose = test::random_pose(part, config.camera, rng);
      const auto result = station.observe(p, pose, 150.0, 1);
      const StationSighting* s = result.best();
      ASSERT_NE(s, nullptr);
      for (int r = 0; r < 3; ++r)
        for (int n = 1; n <= 4; ++n) {
          const double image = tables[r][p].match(s->image.parameters, n).theta_rad;
          err[r][n - 1].push_back(
              std::abs(std::remainder(-std::numbers::pi / 2 - image - pose.theta_rad, part.symmetry_rad())) / kDeg);
        }
    }
  }
  std::printf("thesis LUT, median |error| (rms) over all parts:\n");
  double median[3][4];
  for (int r = 0; r < 3; ++r) {
    std::printf("  %4.0f°:", resolutions[r]);
    for (int n = 0; n < 4; ++n) {
      auto e = err[r][n];
      std::sort(e.begin(), e.end());
      median[r][n] = e[e.size() / 2];
      std::printf("  %d par %5.1f° (%5.1f°)", n + 1, median[r][n], test::rms(e));
    }
    std::printf("\n");
  }
  // Finer tables and more parameters help; one parameter (the aspect ratio) cannot tell θ from −θ.
  EXPECT_LT(median[2][3], median[0][3]);
  EXPECT_LT(median[1][3], median[1][0]);
  EXPECT_GT(median[1][0], 10.0);
}

TEST(Accuracy, ShapesNotInTheLibraryAreReportedUnknown) {
  const StationConfig config;
  CameraStation station(config, library());
  std::mt19937_64 rng(99);
  for (const Part& stranger : test::strangers()) {
    int unknown = 0;
    int seen = 0;
    for (int i = 0; i < 100; ++i) {
      const auto r = station.observe(stranger, test::random_pose(stranger, config.camera, rng), 150.0, 1);
      ASSERT_EQ(r.parts.size(), 1u) << stranger.name();
      ++seen;
      if (r.parts.front().identity == "unknown") ++unknown;
    }
    std::printf("%-16s unknown in %d of %d\n", stranger.name().c_str(), unknown, seen);
    EXPECT_GE(unknown, seen * 95 / 100) << stranger.name();
  }
}

}  // namespace
}  // namespace workcell::vision
