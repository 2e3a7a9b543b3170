// Run-length labelling and moments against OpenCV (connectedComponentsWithStats + moments) on the
// same images, frame-by-frame feeding against the whole image, and the edge samples.
#include <gtest/gtest.h>

#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "support.hpp"
#include "workcell/vision/analysis.hpp"
#include "workcell/vision/blobs.hpp"
#include "workcell/vision/render.hpp"

namespace workcell::vision {
namespace {

using test::library;

// Images with parts, specks, holes and random clutter, in widths that do and do not fill 64-bit words.
std::vector<BinaryImage> test_images() {
  std::vector<BinaryImage> images;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (const int width : {128, 100, 64, 130, 7}) {
    for (int k = 0; k < 6; ++k) {
      BinaryImage image(width, 150);
      RenderConfig rc;
      rc.noise_probability = k < 3 ? 0.01 * k : 0.0;
      Renderer renderer(rc);
      const Part& part = library().parts()[static_cast<std::size_t>(k) % library().parts().size()];
      const Vec2 scale(265.0 / 128, 46.0 / 64);
      renderer.render(part, image_placement(Vec2(u(rng) * width * scale.x(), 30 + u(rng) * 60), 6.28 * u(rng), scale),
                      7, image);
      if (k >= 3) {  // random clutter of every density
        const double density = 0.15 * (k - 2);
        for (int y = 0; y < image.height(); ++y)
          for (int x = 0; x < width; ++x)
            if (u(rng) < density) image.set(x, y, !image.get(x, y));
      }
      images.push_back(image);
    }
  }
  return images;
}

Components label(const BinaryImage& image, bool eight = true, bool edges = true) {
  Labeller labeller({image.width(), 64, eight, edges});
  labeller.add(image);
  Components c;
  labeller.finish(c);
  return c;
}

TEST(Blobs, AreaCentroidBoundsAndSecondMomentsAgreeWithOpenCV) {
  for (const bool eight : {true, false}) {
    for (const auto& image : test_images()) {
      const Components ours = label(image, eight);
      cv::Mat labels, stats, centroids;
      // Wu's algorithm (SAUF) numbers blobs, as ours does, in the raster order of their first pixel.
      const int n = cv::connectedComponentsWithStats(test::to_mat(image), labels, stats, centroids, eight ? 8 : 4,
                                                     CV_32S, cv::CCL_SAUF);
      ASSERT_EQ(static_cast<int>(ours.blobs.size()), n - 1);
      for (int i = 1; i < n; ++i) {
        const Blob& b = ours.blobs[static_cast<std::size_t>(i - 1)];
        ASSERT_EQ(b.sums.n, stats.at<int>(i, cv::CC_STAT_AREA));
        EXPECT_EQ(b.left.index, stats.at<int>(i, cv::CC_STAT_LEFT));
        EXPECT_EQ(b.top.index, stats.at<int>(i, cv::CC_STAT_TOP));
        EXPECT_EQ(b.right.index - b.left.index + 1, stats.at<int>(i, cv::CC_STAT_WIDTH));
        EXPECT_EQ(b.bottom.index - b.top.index + 1, stats.at<int>(i, cv::CC_STAT_HEIGHT));
        const cv::Moments m = cv::moments(labels == i, true);
        const double area = static_cast<double>(b.sums.n);
        EXPECT_EQ(static_cast<double>(b.sums.n), m.m00);
        EXPECT_EQ(static_cast<double>(b.sums.sx), m.m10);
        EXPECT_EQ(static_cast<double>(b.sums.sy), m.m01);
        EXPECT_EQ(static_cast<double>(b.sums.sxx), m.m20);
        EXPECT_EQ(static_cast<double>(b.sums.sxy), m.m11);
        EXPECT_EQ(static_cast<double>(b.sums.syy), m.m02);
        const double cx = static_cast<double>(b.sums.sx) / area;
        const double cy = static_cast<double>(b.sums.sy) / area;
        EXPECT_DOUBLE_EQ(cx, centroids.at<double>(i, 0));
        EXPECT_DOUBLE_EQ(cy, centroids.at<double>(i, 1));
        const double scale = m.m20 + m.m02 + 1;  // for a tolerance in units of the moments' size
        EXPECT_NEAR(static_cast<double>(b.sums.sxx) - cx * static_cast<double>(b.sums.sx), m.mu20, 1e-12 * scale);
        EXPECT_NEAR(static_cast<double>(b.sums.sxy) - cx * static_cast<double>(b.sums.sy), m.mu11, 1e-12 * scale);
        EXPECT_NEAR(static_cast<double>(b.sums.syy) - cy * static_cast<double>(b.sums.sy), m.mu02, 1e-12 * scale);
      }
    }
  }
}

// The analysis reports area, centroid and second moments in mm: OpenCV's, scaled, with each
// pixel's own second moment (a square of side s has s⁴/12) added.
TEST(Blobs, AnalysisMomentsInMillimetresAgreeWithOpenCV) {
  const Vec2 s(265.0 / 128, 46.0 / 64);
  RenderConfig rc;
  Renderer renderer(rc);
  BinaryImage image(128, 200);
  renderer.render(library().get("t-piece"), image_placement(Vec2(130, 70), 0.7, s), 0, image);
  Analyzer analyzer(library(), {128, 200, s}, AnalysisConfig{});
  const auto result = analyzer.analyze(image);
  ASSERT_EQ(result.parts.size(), 1u);
  const Sighting& sighting = result.parts.front();
  const cv::Moments m = cv::moments(test::to_mat(image), true);
  const double a = s.x() * s.y();
  EXPECT_DOUBLE_EQ(sighting.area_mm2, m.m00 * a);
  EXPECT_DOUBLE_EQ(sighting.centroid_mm.x(), (m.m10 / m.m00 + 0.5) * s.x());
  EXPECT_DOUBLE_EQ(sighting.centroid_mm.y(), (m.m01 / m.m00 + 0.5) * s.y());
  EXPECT_NEAR(sighting.moments.xx, a * s.x() * s.x() * (m.mu20 + m.m00 / 12), 1e-9 * sighting.moments.xx);
  EXPECT_NEAR(sighting.moments.yy, a * s.y() * s.y() * (m.mu02 + m.m00 / 12), 1e-9 * sighting.moments.yy);
  EXPECT_NEAR(sighting.moments.xy, a * s.x() * s.y() * m.mu11, 1e-9 * sighting.moments.xx);
}

// The least-area rectangle around the pixel squares, against cv::minAreaRect of their corners.
TEST(Blobs, CircumscribingRectangleAgreesWithOpenCV) {
  const Vec2 s(1.0, 1.0);
  Renderer renderer(RenderConfig{});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 20; ++k) {
    BinaryImage image(160, 160);
    const Part& part = library().parts()[static_cast<std::size_t>(k) % library().parts().size()];
    renderer.render(part, image_placement(Vec2(80, 80), 6.28 * u(rng), s), 0, image);
    Analyzer analyzer(library(), {160, 160, s}, AnalysisConfig{});
    const auto result = analyzer.analyze(image);
    ASSERT_EQ(result.parts.size(), 1u);
    std::vector<cv::Point2f> corners;
    for (int y = 0; y < 160; ++y)
      for (int x = 0; x < 160; ++x)
        if (image.get(x, y))
          for (int c = 0; c < 4; ++c)
            corners.emplace_back(static_cast<float>(x + c % 2), static_cast<float>(y + c / 2));
    const cv::RotatedRect oracle = cv::minAreaRect(corners);
    const Rectangle& ours = result.parts.front().circumscribing;
    EXPECT_NEAR(ours.size_mm.x() * ours.size_mm.y(), oracle.size.area(), 1e-4 * oracle.size.area()) << part.name();
    EXPECT_NEAR(ours.centre_mm.x(), oracle.center.x, 1e-3);
    EXPECT_NEAR(ours.centre_mm.y(), oracle.center.y, 1e-3);
  }
}

TEST(Blobs, FeedingFrameByFrameEqualsTheWholeImage) {
  for (const auto& image : test_images()) {  // 150 rows: three frames of 50
    Labeller whole({image.width(), 50, true, true});
    whole.add(image);
    Components a;
    whole.finish(a);
    Labeller frames({image.width(), 50, true, true});
    for (int f = 0; f < image.height() / 50; ++f) {
      BinaryImage frame(image.width(), 50);
      for (int y = 0; y < 50; ++y)
        for (int x = 0; x < image.width(); ++x) frame.set(x, y, image.get(x, f * 50 + y));
      frames.add(frame);
    }
    Components b;
    frames.finish(b);
    EXPECT_EQ(a.blobs, b.blobs);
    EXPECT_EQ(a.edges, b.edges);
  }
}

TEST(Blobs, FramePixelsAndOpenBlobs) {
  BinaryImage frame(128, 64);
  for (int y = 40; y < 64; ++y) frame.set(10, y, true);  // reaches the frame's last row
  frame.set(100, 5, true);
  Labeller labeller({128, 64, true, false});
  labeller.add(frame);
  EXPECT_EQ(labeller.largest_open_blob(), 24);
  BinaryImage next(128, 64);
  for (int y = 0; y < 6; ++y) next.set(11, y, true);  // diagonal neighbour: the same blob (8-connected)
  labeller.add(next);
  EXPECT_EQ(labeller.largest_open_blob(), 0);
  Components c;
  labeller.finish(c);
  ASSERT_EQ(c.blobs.size(), 2u);  // the speck in row 5 comes first
  EXPECT_EQ(c.blobs[0].sums.n, 1);
  EXPECT_EQ(c.blobs[1].frame_pixels[0], 24);
  EXPECT_EQ(c.blobs[1].frame_pixels[1], 6);
  EXPECT_EQ(c.blobs[1].sums.n, 30);
  EXPECT_FALSE(c.blobs[1].touches_bottom);
}

TEST(Blobs, EdgeSamplesLieBetweenPartAndBackground) {
  BinaryImage image(20, 10);
  image.set(5, 3, true);
  const Components c = label(image);
  ASSERT_EQ(c.blobs.size(), 1u);
  std::vector<EdgeSample> expected{{10, 7, true}, {12, 7, true}, {11, 6, false}, {11, 8, false}};
  std::vector<EdgeSample> got(c.edges.begin(), c.edges.end());
  auto less = [](const EdgeSample& a, const EdgeSample& b) {
    return std::tie(a.x2, a.y2, a.along_row) < std::tie(b.x2, b.y2, b.along_row);
  };
  std::sort(expected.begin(), expected.end(), less);
  std::sort(got.begin(), got.end(), less);
  EXPECT_EQ(got, expected);

  // A filled rectangle with a hole: samples on the outline and around the hole, none inside.
  BinaryImage plate(30, 20);
  for (int y = 2; y < 12; ++y)
    for (int x = 3; x < 20; ++x) plate.set(x, y, !(x == 10 && y == 6));
  const Components p = label(plate);
  ASSERT_EQ(p.blobs.size(), 1u);
  EXPECT_EQ(p.edges.size(), 2u * 10 + 2u * 17 + 4u);
  EXPECT_EQ(p.blobs[0].edge_end - p.blobs[0].edge_begin, p.edges.size());
}

}  // namespace
}  // namespace workcell::vision
