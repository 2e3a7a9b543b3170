#include "workcell/vision/orientation.hpp"

#include "workcell/vision/render.hpp"

#include <fmt/core.h>

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

// The fit's loops are built twice, for the baseline x86-64 and for AVX2, and the loader picks the
// one the CPU runs: the same two-lane code, whose three-operand VEX encoding spares the register
// copies of SSE2's two-operand forms. AVX2 brings no fused multiply-add, so both give the same bits.
#if defined(__x86_64__)
#define FIT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FIT_CLONES
#endif

namespace workcell::vision {

double wrap_angle(double theta_rad, double period_rad) {
  double r = std::fmod(theta_rad, period_rad);
  if (r < 0) r += period_rad;
  return r >= period_rad ? r - period_rad : r;
}

// ---- (a) the thesis's look-up table ----

RectangleParameters rectangle_parameters(const Blob& blob, const Vec2& mm_per_px) {
  const double sx = mm_per_px.x();
  const double sy = mm_per_px.y();
  const double left = blob.left.index;
  const double top = blob.top.index;
  const double x0 = (blob.right.index + 1 - left) * sx;
  const double y0 = (blob.bottom.index + 1 - top) * sy;
  auto mean = [](const Touch& t) { return static_cast<double>(t.sum) / static_cast<double>(t.count) + 0.5; };
  const double x1 = (mean(blob.top) - left) * sx;
  const double y1 = (mean(blob.left) - top) * sy;
  const double x2 = (mean(blob.bottom) - left) * sx;
  const double y2 = (mean(blob.right) - top) * sy;
  const double area = static_cast<double>(blob.sums.n) * sx * sy;
  return {x0 / y0, x1 / x0, y1 / y0, x2 / x0, y2 / y0, area / (x0 * y0)};
}

ParameterTable::ParameterTable(const Part& part, const Vec2& mm_per_px, double resolution_rad, double magnification) {
  if (!(resolution_rad > 0)) throw std::invalid_argument("look-up table resolution must be positive");
  const double period = part.symmetry_rad();
  const int steps = std::max(1, static_cast<int>(std::ceil(period / resolution_rad - 1e-9)));
  const double reach = part.radius_mm() * magnification;
  const int width = static_cast<int>(std::ceil(2 * reach / mm_per_px.x())) + 6;
  const int height = static_cast<int>(std::ceil(2 * reach / mm_per_px.y())) + 6;
  const Vec2 centre(width * mm_per_px.x() / 2, height * mm_per_px.y() / 2);
  RenderConfig still;
  still.blur_samples = 1;
  Renderer renderer(still);
  BinaryImage image(width, height);
  Labeller labeller({width, height, true, false});
  Components found;
  entries_.reserve(static_cast<std::size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    const double theta = i * resolution_rad;
    renderer.render(part, image_placement(centre, theta, mm_per_px, magnification), 0, image);
    labeller.reset();
    labeller.add(image);
    labeller.finish(found);
    const auto largest = std::max_element(found.blobs.begin(), found.blobs.end(),
                                          [](const Blob& a, const Blob& b) { return a.sums.n < b.sums.n; });
    if (largest == found.blobs.end())
      throw std::invalid_argument(
          fmt::format("part '{}' is too small to be seen at {} mm/pixel", part.name(), mm_per_px.x()));
    entries_.push_back({theta, rectangle_parameters(*largest, mm_per_px)});
  }
}

ParameterTable::Match ParameterTable::match(const RectangleParameters& measured, int count) const {
  Match best{0, INFINITY};
  for (const auto& e : entries_) {
    double d = 0;
    for (int j = 0; j < count; ++j) d += (measured[j] - e.p[j]) * (measured[j] - e.p[j]);
    if (d < best.distance) best = {e.theta_rad, d};
  }
  return best;
}

// ---- (b) contour fitting ----

// How far a silhouette's principal axis strays from the part's, times the axis's distinctness:
// at most 0.9° over the accuracy test's poses (13° for the T-piece, distinctness 0.068);
// the coarse search covers twice that around the axis.
constexpr double kAxisStray_rad = 2 * std::numbers::pi / 180;

ContourModel::ContourModel(const Part& part, double cell_mm, double band_mm)
    : part_(&part), per_cell_(1 / cell_mm), band_mm_(band_mm) {
  Vec2 lo = Vec2::Constant(INFINITY);
  Vec2 hi = Vec2::Constant(-INFINITY);
  for (const auto& s : part.boundary()) {
    lo = lo.cwiseMin(s.a).cwiseMin(s.b);
    hi = hi.cwiseMax(s.a).cwiseMax(s.b);
  }
  origin_ = lo - Vec2::Constant(band_mm);
  nx_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * band_mm) / cell_mm)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * band_mm) / cell_mm)) + 1;
  last_x_ = nx_ - 1;
  last_y_ = ny_ - 1;
  // Built in single precision, as tabulated; the cells' coefficients are worked out widened.
  std::vector<float> d(static_cast<std::size_t>(nx_) * ny_, static_cast<float>(band_mm));

  // The sign, row by row: nodes inside the material are negative.
  const auto& regions = part.regions();
  std::vector<std::pair<double, int>> crossings;
  for (int j = 0; j < ny_; ++j) {
    const double y = origin_.y() + j * cell_mm;
    crossings.clear();
    for (int r = 0; r < static_cast<int>(regions.size()); ++r) {
      const auto& v = regions[r].vertices;
      for (std::size_t i = 0, k = v.size() - 1; i < v.size(); k = i++)
        if ((v[i].y() > y) != (v[k].y() > y))
          crossings.emplace_back(v[i].x() + (y - v[i].y()) * (v[k].x() - v[i].x()) / (v[k].y() - v[i].y()), r);
    }
    std::sort(crossings.begin(), crossings.end());
    std::uint32_t mask = 0;
    for (std::size_t c = 0; c + 1 < crossings.size(); ++c) {
      mask ^= std::uint32_t{1} << crossings[c].second;
      bool in = false;
      for (std::size_t r = 0; r < regions.size(); ++r) {
        const bool bit = (mask >> r) & 1u;
        in = regions[r].cut ? in && !bit : in || bit;
      }
      if (!in) continue;
      const int i0 = std::max(0, static_cast<int>(std::ceil((crossings[c].first - origin_.x()) / cell_mm)));
      const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((crossings[c + 1].first - origin_.x()) / cell_mm)));
      for (int i = i0; i <= i1; ++i) d[static_cast<std::size_t>(j) * nx_ + i] = -static_cast<float>(band_mm);
    }
  }
  // The magnitude: distance to the nearest outline piece within the band.
  for (const auto& s : part.boundary()) {
    const Vec2 e = s.b - s.a;
    const double len2 = e.squaredNorm();
    const int i0 = std::max(0, static_cast<int>((std::min(s.a.x(), s.b.x()) - band_mm - origin_.x()) / cell_mm));
    const int i1 =
        std::min(nx_ - 1, static_cast<int>((std::max(s.a.x(), s.b.x()) + band_mm - origin_.x()) / cell_mm) + 1);
    const int j0 = std::max(0, static_cast<int>((std::min(s.a.y(), s.b.y()) - band_mm - origin_.y()) / cell_mm));
    const int j1 =
        std::min(ny_ - 1, static_cast<int>((std::max(s.a.y(), s.b.y()) + band_mm - origin_.y()) / cell_mm) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 p = origin_ + Vec2(i, j) * cell_mm;
        const double t = std::clamp((p - s.a).dot(e) / len2, 0.0, 1.0);
        const float dist = static_cast<float>((p - s.a - t * e).norm());
        float& cell = d[static_cast<std::size_t>(j) * nx_ + i];
        if (dist < std::abs(cell)) cell = std::copysign(dist, cell);
      }
  }
  cells_.reserve(static_cast<std::size_t>(nx_ - 1) * (ny_ - 1));
  for (int j = 0; j + 1 < ny_; ++j)
    for (int i = 0; i + 1 < nx_; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
      const double d00 = d[k], d10 = d[k + 1], d01 = d[k + nx_], d11 = d[k + nx_ + 1];
      cells_.push_back({d00, d10 - d00, d01 - d00, d11 - d10 - d01 + d00});
    }
  // The second moments about the centroid, by Green's theorem over the true outline.
  double xx = 0, yy = 0, xy = 0;
  for (const auto& s : part.boundary()) {
    const Vec2& a = s.a;
    const Vec2& b = s.b;
    const double w = a.x() * b.y() - b.x() * a.y();
    xx += w * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) / 12;
    yy += w * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) / 12;
    xy += w * (a.x() * b.y() + 2 * a.x() * a.y() + 2 * b.x() * b.y() + b.x() * a.y()) / 24;
  }
  principal_axis_ = {wrap_angle(0.5 * std::atan2(2 * xy, xx - yy), std::numbers::pi),
                     std::hypot(xx - yy, 2 * xy) / (xx + yy)};
}

namespace {

// One sample against a pose. The sample lies within half a pixel of the outline along its line, so
// its error there is σ = pixel / √12; projected on the outline's normal n it is σ / |n · line|,
// floored at 0.3 (grazing lines say little). With the model's slope m (the normal's direction, not
// of unit length) that is σ_n² = σ² · max(0.09 m², (m · line)²) / m²: no root, one quotient.
template <class T>
struct ResidualOf {
  T d;       // signed distance in the image (mm)
  T z2;      // (d / σ_n)²
  T mx, my;  // m, in the image
  T m2;      // |m|²
  T weight;  // 1 / (σ_n² · m²): the Gauss–Newton weight of a Jacobian taken along m
};
using Lanes = ContourModel::Lanes;
using Residual = ResidualOf<double>;
using Residuals = ResidualOf<Lanes>;  // of two samples, one in each lane

double larger(double a, double b) { return std::max(a, b); }
Lanes larger(Lanes a, Lanes b) { return a < b ? b : a; }  // std::max's choice, lane by lane

// Closer than this to a pose another start has converged to, a start would end there too.
constexpr double kSameTheta_rad = 0.5 * std::numbers::pi / 180;
constexpr double kSamePosition_mm = 0.5;

// Samples of a coarse hypothesis scored between tests of its bound.
constexpr std::size_t kBoundSamples = 4;

class Fitter {
 public:
  Fitter(const ContourModel& model, std::span<const FitSample> samples, double magnification, const Vec2& mm_per_px,
         const FitOptions& options)
      : model_(model),
        k_(magnification),
        to_cell_(model.per_cell() / magnification),
        options_(options),
        clip2_(options.clip * options.clip) {
    // Indexed by along_row, not chosen by a branch: rows and columns come mixed in no pattern.
    const double variance[2] = {mm_per_px.y() * mm_per_px.y() / 12, mm_per_px.x() * mm_per_px.x() / 12};
    samples_.reserve(samples.size());
    for (const FitSample& f : samples) {
      const double row = f.along_row;
      samples_.push_back({f.p_mm.x(), f.p_mm.y(), row, 1 - row, variance[f.along_row]});
    }
  }

  // A pose with its rotation, and the map from the image to the model's grid, worked out once for
  // all samples: f = (diag(1, −1) · R(−θ) · (p − t) / k − grid origin) · per cell = A · p + e.
  struct Pose {
    double c, s;
    double tx, ty;
    double a, b;  // A = [[a, b], [b, −a]]
    double ex, ey;
  };
  Pose pose(double theta, const Vec2& t) const {
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    const double a = c * to_cell_;
    const double b = s * to_cell_;
    const Vec2& o = model_.grid_origin();
    const double per_cell = model_.per_cell();
    return {c,
            s,
            t.x(),
            t.y(),
            a,
            b,
            -(a * t.x() + b * t.y()) - o.x() * per_cell,
            -(b * t.x() - a * t.y()) - o.y() * per_cell};
  }

  // A sample with what its sampling line implies, worked out once: row and column samples come
  // mixed in no pattern, so choosing per evaluation would be a branch mispredicted at every turn.
  // Fields, not two-vectors: a pair of samples puts each field in the two lanes of one vector
  // (residuals), where one sample's x and y side by side would cost shuffles.
  struct Sample {
    double x_mm, y_mm;
    double line_x, line_y;  // the sampling line's direction, (1, 0) along a row or (0, 1) along a column
    double variance;        // σ² of the sample's position along it
  };

  // What follows the model's look-up, for one sample or two side by side.
  template <class T>
  ResidualOf<T> weigh(T dist, T gx, T gy, T line_x, T line_y, T variance, const Pose& pose) const {
    dist = dist * k_;
    const T mx = pose.c * gx + pose.s * gy;  // m = R(θ) · diag(1, −1) · g
    const T my = pose.s * gx - pose.c * gy;
    const T m2 = mx * mx + my * my;
    const T across = mx * line_x + my * line_y;  // mx or my exactly: the other term is ±0
    const T weight = 1.0 / (variance * larger(0.09 * m2, across * across));
    return {dist, dist * dist * m2 * weight, mx, my, m2, weight};
  }

  Residual residual(const Sample& f, const Pose& pose) const {
    double gx, gy;
    const double dist = model_.distance_at_cell(pose.a * f.x_mm + pose.b * f.y_mm + pose.ex,
                                                pose.b * f.x_mm - pose.a * f.y_mm + pose.ey, gx, gy);
    return weigh(dist, gx, gy, f.line_x, f.line_y, f.variance, pose);
  }

  // The residuals of two samples, bit for bit those of each alone.
  Residuals residuals(const Sample& f, const Sample& g, const Pose& pose) const {
    const Lanes x{f.x_mm, g.x_mm};
    const Lanes y{f.y_mm, g.y_mm};
    const Lanes fx = pose.a * x + pose.b * y + pose.ex;
    const Lanes fy = pose.b * x - pose.a * y + pose.ey;
    Lanes dist, gx, gy;
    if (!model_.distance_at_cells(fx, fy, dist, gx, gy))
      for (int l = 0; l < 2; ++l) {
        double sx, sy;
        dist[l] = model_.distance_at_cell(fx[l], fy[l], sx, sy);
        gx[l] = sx;
        gy[l] = sy;
      }
    return weigh(dist, gx, gy, Lanes{f.line_x, g.line_x}, Lanes{f.line_y, g.line_y}, Lanes{f.variance, g.variance},
                 pose);
  }

  // A running sum of truncated squared residuals over every stride-th sample.
  struct Tally {
    double sum = 0;
    std::size_t n = 0, in = 0;
    std::size_t next = 0;  // index of the next sample to add

    void add(double z2, double clip2) {
      in += z2 < clip2;  // no branch: in a coarse search, inliers and outliers alternate
      sum += std::min(z2, clip2);
      ++n;
    }
    double mean(std::size_t count) const { return count ? sum / static_cast<double>(count) : INFINITY; }
    double inlier_fraction() const { return n ? static_cast<double>(in) / static_cast<double>(n) : 0.0; }
  };

  // Adds the samples order[tally.next] up to (not including) order[end].
  void accumulate(const Pose& pose, std::span<const std::uint32_t> order, std::size_t end, Tally& tally) const {
    end = std::min(end, order.size());
    Tally sum = tally;  // a local copy stays in registers: the samples could alias the caller's
    for (; sum.next + 1 < end; sum.next += 2) {
      const Residuals r = residuals(samples_[order[sum.next]], samples_[order[sum.next + 1]], pose);
      sum.add(r.z2[0], clip2_);
      sum.add(r.z2[1], clip2_);
    }
    if (sum.next < end) sum.add(residual(samples_[order[sum.next++]], pose).z2, clip2_);
    tally = sum;
  }

  Tally score(double theta, const Vec2& t, std::size_t stride) const {
    Tally tally;
    const Pose at = pose(theta, t);
    std::size_t i = 0;
    for (; i + stride < samples_.size(); i += 2 * stride) {
      const Residuals r = residuals(samples_[i], samples_[i + stride], at);
      tally.add(r.z2[0], clip2_);
      tally.add(r.z2[1], clip2_);
    }
    if (i < samples_.size()) tally.add(residual(samples_[i], at).z2, clip2_);
    return tally;
  }

  std::size_t size() const { return samples_.size(); }

  // The two best of a coarse search over the angles `hypotheses` with the position fixed, on every
  // stride-th sample. Branch and bound: a partial sum bounds a hypothesis's score from below (the
  // terms are not negative), so hypotheses are completed in the order of their bound over the first
  // samples, and each is dropped as soon as its bound shows it cannot enter the best two. Ties go to
  // the earlier hypothesis, as in a plain scan. The samples are summed in an order whose every
  // prefix spreads around the outline (0, 16, 8, 24, 4, … of 32): consecutive samples lie along one
  // stretch of edge, which a wrong angle can fit as well as the right one, so that a partial sum in
  // outline order bounds little until it is nearly complete.
  std::vector<double> coarse_search(std::span<const double> hypotheses, const Vec2& position,
                                    std::size_t stride) const {
    const std::size_t count = (size() + stride - 1) / stride;
    std::vector<std::uint32_t> order;
    order.reserve(count);
    std::size_t gap = std::bit_floor(count);
    for (std::size_t k = 0; k < count; k += gap) order.push_back(static_cast<std::uint32_t>(k * stride));
    for (; gap > 1; gap /= 2)
      for (std::size_t k = gap / 2; k < count; k += gap) order.push_back(static_cast<std::uint32_t>(k * stride));
    const std::size_t head = std::min(count, kBoundSamples);
    struct Hypothesis {
      Pose pose;
      Tally tally;
      double bound;
      std::size_t index;
    };
    std::vector<Hypothesis> coarse;
    coarse.reserve(hypotheses.size());
    for (std::size_t h = 0; h < hypotheses.size(); ++h) {
      Hypothesis& c = coarse.emplace_back(Hypothesis{pose(hypotheses[h], position), {}, 0, h});
      accumulate(c.pose, order, head, c.tally);
      c.bound = c.tally.mean(count);
    }
    std::sort(coarse.begin(), coarse.end(), [](const Hypothesis& a, const Hypothesis& b) {
      return a.bound < b.bound || (a.bound == b.bound && a.index < b.index);
    });
    double best[2] = {INFINITY, INFINITY};
    std::size_t best_index[2] = {hypotheses.size(), hypotheses.size()};
    for (Hypothesis& c : coarse) {
      while (c.bound <= best[1] && c.tally.next < count) {
        accumulate(c.pose, order, c.tally.next + kBoundSamples, c.tally);
        c.bound = c.tally.mean(count);
      }
      if (c.bound > best[1]) continue;
      const double s = c.bound;
      auto before = [&](int k) { return s < best[k] || (s == best[k] && c.index < best_index[k]); };
      if (before(0)) {
        best[1] = best[0];
        best_index[1] = best_index[0];
        best[0] = s;
        best_index[0] = c.index;
      } else if (before(1)) {
        best[1] = s;
        best_index[1] = c.index;
      }
    }
    std::vector<double> starts;
    for (std::size_t k = 0; k < std::min<std::size_t>(2, hypotheses.size()); ++k)
      starts.push_back(hypotheses[best_index[k]]);
    return starts;
  }

  // Gauss–Newton over every stride-th sample, until the step is below what the pixels can tell
  // (0.001°, 0.001 mm) or the iterations run out; the clip is wider at first so that a coarse start
  // can still pull in. Each pass also scores the pose it linearises about, and a converged fit stays
  // there, so the tally returned is the final pose's without a pass of its own. A start that comes
  // within 0.5° and 0.5 mm of `found` (where another start has converged) would end there too: it is
  // dropped, and nothing is returned.
  struct Found {
    double theta;
    Vec2 t;
    double period;
  };
  FIT_CLONES std::optional<Tally> refine(double& theta, Vec2& t, std::size_t stride, bool widen,
                                         const std::optional<Found>& found = std::nullopt) const {
    for (int it = 0; it < options_.refine_iterations; ++it) {
      const double clip = widen && it < 3 ? 2 * options_.clip : options_.clip;
      // The normal equations' upper triangle and right side, summed lane by lane (in registers):
      // the even-numbered samples' terms in one lane, the odd-numbered in the other.
      Lanes h00{}, h01{}, h02{}, h11{}, h12{}, h22{}, b0{}, b1{}, b2{};
      Tally tally;
      int used = 0;
      const Pose at = pose(theta, t);
      const double clip_z2 = clip * clip;
      // Adds the terms of a pair's first `lanes` samples.
      auto add = [&](const Residuals& r, const Lanes& arm_x, const Lanes& arm_y, int lanes) {
        // d rises as the model turns away (−m · J·arm) or moves away (−m) from the sample.
        const Lanes j0 = -(r.mx * -arm_y + r.my * arm_x);
        const Lanes j1 = -r.mx;
        const Lanes j2 = -r.my;
        // An outlier's terms are zeroed: no branch on the quotient.
        const auto filled = Lanes{0, 1} < static_cast<double>(lanes);
        const auto kept = ~(r.z2 > clip_z2) & filled;
        const Lanes w = kept ? r.weight : Lanes{};
        const Lanes wd = w * Lanes{std::sqrt(r.m2[0]), std::sqrt(r.m2[1])} * r.d;
        h00 += w * j0 * j0;
        h01 += w * j0 * j1;
        h02 += w * j0 * j2;
        h11 += w * j1 * j1;
        h12 += w * j1 * j2;
        h22 += w * j2 * j2;
        b0 += wd * j0;
        b1 += wd * j1;
        b2 += wd * j2;
        used -= static_cast<int>(kept[0] + kept[1]);  // a true lane is −1
        for (int l = 0; l < lanes; ++l) tally.add(r.z2[l], clip2_);
      };
      std::size_t i = 0;
      for (; i + stride < samples_.size(); i += 2 * stride) {
        const Sample& f = samples_[i];
        const Sample& g = samples_[i + stride];
        add(residuals(f, g, at), Lanes{f.x_mm, g.x_mm} - at.tx, Lanes{f.y_mm, g.y_mm} - at.ty, 2);
      }
      if (i < samples_.size()) {
        const Sample& f = samples_[i];
        add(residuals(f, f, at), Lanes{f.x_mm, f.x_mm} - at.tx, Lanes{f.y_mm, f.y_mm} - at.ty, 1);
      }
      if (used < 3) return tally;
      auto both = [](const Lanes& v) { return v[0] + v[1]; };
      const double ridge = 1e-9;  // keeps the normal equations solvable when a direction is unseen
      Eigen::Matrix3d h;
      h << ridge + both(h00), both(h01), both(h02), both(h01), ridge + both(h11), both(h12), both(h02), both(h12),
          ridge + both(h22);
      const Eigen::Vector3d step = -h.ldlt().solve(Eigen::Vector3d(both(b0), both(b1), both(b2)));
      if (std::abs(step[0]) < 2e-5 && std::hypot(step[1], step[2]) < 1e-3) return tally;
      theta += step[0];
      t += Vec2(step[1], step[2]);
      if (found && std::abs(std::remainder(theta - found->theta, found->period)) < kSameTheta_rad &&
          (t - found->t).norm() < kSamePosition_mm)
        return std::nullopt;
    }
    return score(theta, t, stride);
  }

 private:
  const ContourModel& model_;
  std::vector<Sample> samples_;
  double k_;
  double to_cell_;  // the model's cells per image mm, on the part's magnified top face
  FitOptions options_;
  double clip2_;
};

}  // namespace

FIT_CLONES PoseFit fit_pose(const ContourModel& model, std::span<const FitSample> samples, const Vec2& start_mm,
                            double axis_rad, double magnification, const Vec2& mm_per_px, const FitOptions& options) {
  PoseFit out;
  out.position_mm = start_mm;
  out.score = INFINITY;
  if (samples.empty()) return out;
  const double period = model.part().symmetry_rad();
  Fitter fitter(model, samples, magnification, mm_per_px, options);
  const std::size_t stride =
      std::max<std::size_t>(1, samples.size() / static_cast<std::size_t>(std::max(1, options.coarse_samples)));

  // The coarse hypotheses: steps of options.coarse_step_rad around each direction of the principal
  // axis, as far as the silhouette's axis may stray from the part's (the image is mirrored: image
  // axis = θ − part axis), or over the whole period where that leaves nothing out (a square, a disc).
  const auto& axis = model.principal_axis();
  const double turn = std::min(period, std::numbers::pi);  // between the axis's directions
  const double stray = kAxisStray_rad / axis.distinctness;
  std::vector<double> hypotheses;
  double spacing = options.coarse_step_rad;  // between neighbouring hypotheses
  if (2 * stray < turn) {
    const int side = static_cast<int>(stray / options.coarse_step_rad);
    for (double seed = wrap_angle(axis_rad + axis.angle_rad, turn); seed < period; seed += std::numbers::pi)
      for (int i = -side; i <= side; ++i) hypotheses.push_back(seed + i * options.coarse_step_rad);
  } else {
    const int steps = std::max(1, static_cast<int>(std::round(period / options.coarse_step_rad)));
    for (int h = 0; h < steps; ++h) hypotheses.push_back(h * period / steps);
    spacing = period / steps;
  }
  std::vector<double> starts = fitter.coarse_search(hypotheses, start_mm, stride);
  // A second start next to the first lies in its basin: it would converge where the first does, and
  // be dropped there (docs/vision.md), so it is not tried.
  if (starts.size() == 2 && hypotheses.size() > 2 &&
      std::abs(std::remainder(starts[1] - starts[0], period)) < 1.5 * spacing)
    starts.pop_back();

  // Each start converges on a subset of the samples; the best there is polished on all of them.
  const std::size_t subset = std::max<std::size_t>(1, stride / 2);
  double best_theta = 0;
  Vec2 best_t = start_mm;
  double best = INFINITY;
  std::optional<Fitter::Found> found;
  for (double theta : starts) {
    Vec2 t = start_mm;
    const auto tally = fitter.refine(theta, t, subset, true, found);
    if (!tally) continue;
    if (tally->mean(tally->n) < best) {
      best = tally->mean(tally->n);
      best_theta = theta;
      best_t = t;
    }
    found = Fitter::Found{theta, t, period};
  }
  const Fitter::Tally tally = *fitter.refine(best_theta, best_t, 1, false);
  out.score = tally.mean(tally.n);
  out.theta_rad = wrap_angle(best_theta, period);
  out.position_mm = best_t;
  out.inlier_fraction = tally.inlier_fraction();
  return out;
}

}  // namespace workcell::vision
