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
  // Two grid points side by side, one in each lane: the fit scores its samples in pairs, so that
  // one packed instruction does the work of two (the quotient of its weight above all). True when
  // both lie inside the grid on a slope; otherwise nothing is written, and each is looked up alone.
  using Lanes = double __attribute__((vector_size(16)));
  bool distance_at_cells(Lanes fx, Lanes fy, Lanes& distance, Lanes& slope_x, Lanes& slope_y) const;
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
  // The interpolant and its gradient at (tx, ty) within a cell, for one point or two in lanes.
  template <class T>
  static T interpolate(T d00, T dx, T dy, T dxy, T tx, T ty, T& slope_x, T& slope_y) {
    slope_x = dx + dxy * ty;
    slope_y = dy + dxy * tx;
    return d00 + dx * tx + slope_y * ty;
  }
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
  const double d = interpolate(c.d00, c.dx, c.dy, c.dxy, tx, ty, slope_x, slope_y);
  if (!(slope_x * slope_x + slope_y * slope_y > 1e-24)) {
    slope_x = 1;
    slope_y = 0;
  }
  return d;
}

inline bool ContourModel::distance_at_cells(Lanes fx, Lanes fy, Lanes& distance, Lanes& slope_x, Lanes& slope_y) const {
  const auto inside = (fx >= 0.0) & (fy >= 0.0) & (fx < last_x_) & (fy < last_y_);
  if (!(inside[0] & inside[1])) return false;
  const int i0 = static_cast<int>(fx[0]), i1 = static_cast<int>(fx[1]);
  const int j0 = static_cast<int>(fy[0]), j1 = static_cast<int>(fy[1]);
  const Lanes tx = fx - Lanes{static_cast<double>(i0), static_cast<double>(i1)};
  const Lanes ty = fy - Lanes{static_cast<double>(j0), static_cast<double>(j1)};
  const Cell& a = cells_[static_cast<std::size_t>(j0) * (nx_ - 1) + i0];
  const Cell& b = cells_[static_cast<std::size_t>(j1) * (nx_ - 1) + i1];
  Lanes sx, sy;
  const Lanes d =
      interpolate(Lanes{a.d00, b.d00}, Lanes{a.dx, b.dx}, Lanes{a.dy, b.dy}, Lanes{a.dxy, b.dxy}, tx, ty, sx, sy);
  const auto sloped = sx * sx + sy * sy > 1e-24;
  if (!(sloped[0] & sloped[1])) return false;
  distance = d;
  slope_x = sx;
  slope_y = sy;
  return true;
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
