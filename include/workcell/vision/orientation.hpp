#pragma once
// Orientation of a silhouette, by two methods.
//
// (a) The thesis's look-up table (2.1.2.2). Set-up phase: each part's profile is rotated in steps of
//     the table resolution, and at every step the dimensionless parameters of its circumscribing
//     rectangle are stored with the angle. Operational phase: the parameters measured on the
//     silhouette are matched against the table (the entry with the least squared difference over
//     the first 1 to 4 parameters wins). Fig. 2.5, which defined the parameters, is lost; they are
//     defined anew here in its spirit (docs/errata.md, Vision; docs/vision.md). The circumscribing rectangle is the
//     silhouette's bounding rectangle in the image axes, x0 wide and y0 high; the silhouette touches
//     its top side x1 from the left, its left side y1 from the top, its bottom side x2 from the left
//     and its right side y2 from the top (each the mean over the pixels in that extreme row or
//     column); A is the silhouette's area:
//        P1 = x0/y0   P2 = x1/x0   P3 = y1/y0   P4 = x2/x0   P5 = y2/y0   P6 = A/(x0·y0)
//
// (b) Contour fitting (the modern method): the part's true outline, as a signed distance field in
//     the part frame, is fitted to the edge samples of the silhouette (where the outline crosses
//     rows and columns of pixels) by a coarse search over the angle followed by Gauss–Newton on
//     (θ, x, y) with a truncated quadratic loss. Each residual is the distance along the sampling
//     line in units of the quantisation error (pixel size / √12), so a correct fit scores about 1.
//     It resolves the full turn except where the part's rotational symmetry forbids.

#include <array>
#include <span>
#include <vector>

#include "workcell/vision/blobs.hpp"
#include "workcell/vision/parts.hpp"

namespace workcell::vision {

// ---- (a) the thesis's look-up table ----

inline constexpr int kRectangleParameters = 6;
using RectangleParameters = std::array<double, kRectangleParameters>;

// P1 … P6 of a blob whose pixels are mm_per_px in size.
RectangleParameters rectangle_parameters(const Blob& blob, const Vec2& mm_per_px);

class ParameterTable {
 public:
  struct Entry {
    double theta_rad;
    RectangleParameters p;
  };
  struct Match {
    double theta_rad;
    double distance;  // sum of squared differences of the matched parameters
  };

  // Set-up phase: renders the part (noise-free, still) at every step of `resolution_rad` over its
  // symmetry period, in images of the given pixel size, and stores the parameters.
  ParameterTable(const Part& part, const Vec2& mm_per_px, double resolution_rad, double magnification = 1.0);

  // Operational phase: the entry nearest to `measured` over its first `count` (1 … 6) parameters.
  Match match(const RectangleParameters& measured, int count) const;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

// ---- (b) contour fitting ----

// Signed distance to a part's true outline in the part frame (mm, positive outside the material),
// tabulated on a grid within `band_mm` of the outline and clamped to ±band_mm beyond it.
class ContourModel {
 public:
  explicit ContourModel(const Part& part, double cell_mm = 0.5, double band_mm = 6.0);
  const Part& part() const { return *part_; }
  double band_mm() const { return band_mm_; }
  // The part's principal axis (of its second moments about the centroid), in the part frame.
  struct PrincipalAxis {
    double angle_rad;     // in [0, π)
    double distinctness;  // (λ1 − λ2) / (λ1 + λ2): 0 for a square or a disc, 1 for a line
  };
  const PrincipalAxis& principal_axis() const { return principal_axis_; }
  // Distance at p, and the direction of its gradient (the outward normal of the nearest outline;
  // not of unit length, and never zero).
  double distance(const Vec2& p, Vec2& slope) const;
  // The same at grid coordinates f = (p − grid_origin) · per_cell, in scalars: the fit folds the map
  // into each pose's transform, and calls this thousands of times per part (inline). The slope is
  // the gradient per cell; far outside the grid it points along p, scaled by per_cell.
  double distance_at_cell(double fx, double fy, double& slope_x, double& slope_y) const;
  const Vec2& grid_origin() const { return origin_; }
  double per_cell() const { return per_cell_; }

 private:
  const Part* part_;
  // 1 / the grid's cell (mm): a product instead of a quotient, the same for a power-of-two cell.
  double per_cell_;
  double band_mm_;
  Vec2 origin_;  // part-frame position of grid node (0, 0)
  int nx_ = 0, ny_ = 0;
  // The last cell's far corner, nx_ − 1 and ny_ − 1: compared with as doubles, converted once.
  double last_x_ = 0, last_y_ = 0;
  // A cell's bilinear interpolant d00 + dx·tx + dy·ty + dxy·tx·ty, from the single-precision values
  // at its corners: worked out once and stored together, a look-up reads 32 contiguous bytes (not
  // two rows) and interpolates with four products instead of ten.
  struct Cell {
    double d00, dx, dy, dxy;
  };
  std::vector<Cell> cells_;  // (nx_ − 1) · (ny_ − 1), row by row
  PrincipalAxis principal_axis_{0, 0};
};

inline double ContourModel::distance_at_cell(double fx, double fy, double& slope_x, double& slope_y) const {
  if (!(fx >= 0 && fy >= 0 && fx < last_x_ && fy < last_y_)) {
    // Far outside the grid: outside the material, away from the centroid.
    slope_x = fx + origin_.x() * per_cell_;
    slope_y = fy + origin_.y() * per_cell_;
    if (!(slope_x * slope_x + slope_y * slope_y > 0)) {
      slope_x = 1;
      slope_y = 0;
    }
    return band_mm_;
  }
  const int i = static_cast<int>(fx);
  const int j = static_cast<int>(fy);
  const double tx = fx - i;
  const double ty = fy - j;
  const Cell& c = cells_[static_cast<std::size_t>(j) * (nx_ - 1) + i];
  slope_x = c.dx + c.dxy * ty;
  slope_y = c.dy + c.dxy * tx;
  const double d = c.d00 + c.dx * tx + slope_y * ty;
  if (!(slope_x * slope_x + slope_y * slope_y > 1e-24)) {
    slope_x = 1;
    slope_y = 0;
  }
  return d;
}

inline double ContourModel::distance(const Vec2& p, Vec2& slope) const {
  const double fx = (p.x() - origin_.x()) * per_cell_;
  const double fy = (p.y() - origin_.y()) * per_cell_;
  double sx, sy;
  const double d = distance_at_cell(fx, fy, sx, sy);
  slope = Vec2(sx, sy);
  return d;
}

// An edge sample in image mm; the outline crossed the sampling line (a row, or a column) near it.
struct FitSample {
  Vec2 p_mm;
  bool along_row;
};

struct FitOptions {
  double coarse_step_rad = 0.0872664626;  // 5°
  int coarse_samples = 32;                // edge samples scored per coarse hypothesis
  int refine_iterations = 8;
  double clip = 3.0;  // residuals beyond this many quantisation errors count as outliers
};

struct PoseFit {
  double theta_rad = 0;             // of the part's x axis, image angle (from +x toward +y), in [0, symmetry)
  Vec2 position_mm = Vec2::Zero();  // of the part's centroid in the image (mm)
  double score = 0;                 // mean truncated squared normalised residual (≈1 when right)
  double inlier_fraction = 0;       // samples within the clip
};

// Fits the model to the samples, starting from the silhouette's centroid and near its principal
// axis (image angle, either direction); the part's top face is magnified by `magnification` in the image.
PoseFit fit_pose(const ContourModel& model, std::span<const FitSample> samples, const Vec2& start_mm, double axis_rad,
                 double magnification, const Vec2& mm_per_px, const FitOptions& options);

// Reduces an angle to [0, period).
double wrap_angle(double theta_rad, double period_rad);

}  // namespace workcell::vision
