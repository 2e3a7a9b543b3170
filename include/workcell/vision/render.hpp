#pragma once
// Renders part silhouettes as a binary camera sees them: the fraction of each pixel covered by the
// part is integrated (exactly along each sub-row, sampled over sub-rows and over the exposure, during
// which the part moves), the pixel's intensity follows from the lighting and the reflectances, and
// the camera thresholds it; salt-and-pepper noise then flips pixels at random.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "workcell/vision/image.hpp"
#include "workcell/vision/parts.hpp"

namespace workcell::vision {

struct RenderConfig {
  int supersample = 4;             // sub-rows sampled per pixel; coverage along a sub-row is exact
  int blur_samples = 4;            // instants sampled over the exposure (the blur itself is set by the placement)
  double threshold = 0.5;          // camera threshold, as a fraction of a fully lit belt's intensity
  double edge_falloff = 0.0;       // fraction of light lost at the window's lateral edges (quadratic)
  double noise_probability = 0.0;  // salt and pepper: each pixel flips with this probability
  double part_reflectance = 0.0;   // part brightness relative to the belt's (a dark part)
  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// How a part lies in an image: pixel coordinates = linear · p + offset for p in the part frame (mm)
// at the start of the exposure; over the exposure the silhouette moves by blur_px (pixels).
struct Placement {
  Eigen::Matrix2d linear = Eigen::Matrix2d::Identity();
  Vec2 offset = Vec2::Zero();
  Vec2 blur_px = Vec2::Zero();
};

// The placement of a part in image coordinates (mm; x right, y down; see image.hpp) with its centroid
// at position_mm and its x axis at theta from +x toward +y, the image being a top view: the part's
// y axis (90° counter-clockwise from x seen from above) points to image angle theta − 90°.
// `magnification` scales the part about its centroid (parallax of its top face).
Placement image_placement(const Vec2& position_mm, double theta_rad, const Vec2& mm_per_px, double magnification = 1.0);

class Renderer {
 public:
  explicit Renderer(RenderConfig config);
  const RenderConfig& config() const { return config_; }

  // Draws the silhouette into `image`, overwriting every pixel; the noise is drawn from `seed`.
  void render(const Part& part, const Placement& placement, std::uint64_t seed, BinaryImage& image);

 private:
  struct Edge {
    double y0, y1;  // y0 < y1 (pixels)
    double x0;      // x at y0
    double dxdy;
    int region;
  };
  struct Crossing {
    double x;
    int region;
  };
  RenderConfig config_;
  std::vector<Edge> edges_;
  std::vector<Crossing> crossings_;
  std::vector<double> coverage_;
  std::vector<double> light_;
};

}  // namespace workcell::vision
