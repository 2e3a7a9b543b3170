#include "workcell/vision/orientation.hpp"

#include "workcell/vision/render.hpp"

#include <fmt/core.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  d_.assign(static_cast<std::size_t>(nx_) * ny_, static_cast<float>(band_mm));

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
      for (int i = i0; i <= i1; ++i) d_[static_cast<std::size_t>(j) * nx_ + i] = -static_cast<float>(band_mm);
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
        float& cell = d_[static_cast<std::size_t>(j) * nx_ + i];
        if (dist < std::abs(cell)) cell = std::copysign(dist, cell);
      }
  }
}

namespace {

struct Residual {
  double d;     // signed distance in the image (mm)
  double inv;   // 1 / (its standard error along the sampling line, projected on the normal)
  Vec2 normal;  // outward normal in the image
};

// Samples of a coarse hypothesis scored between tests of its bound.
constexpr std::size_t kBoundSamples = 8;

class Fitter {
 public:
  Fitter(const ContourModel& model, std::span<const FitSample> samples, double magnification, const Vec2& mm_per_px,
         const FitOptions& options)
      : model_(model),
        samples_(samples),
        k_(magnification),
        options_(options),
        sigma_row_(mm_per_px.x() / std::sqrt(12.0)),
        sigma_column_(mm_per_px.y() / std::sqrt(12.0)) {}

  // A pose with its rotation worked out once for all samples.
  struct Pose {
    double c, s;
    Vec2 t;
    Pose(double theta, const Vec2& position) : c(std::cos(theta)), s(std::sin(theta)), t(position) {}
  };

  Residual residual(const FitSample& f, const Pose& pose) const {
    const double c = pose.c;
    const double s = pose.s;
    const Vec2 d = f.p_mm - pose.t;
    // Image to part frame: q = diag(1, −1) · R(−θ) · d / k.
    const Vec2 q((c * d.x() + s * d.y()) / k_, (s * d.x() - c * d.y()) / k_);
    Vec2 g;
    const double dist = model_.distance(q, g) * k_;
    const Vec2 n(c * g.x() + s * g.y(), s * g.x() - c * g.y());  // R(θ) · diag(1, −1) · g
    // The sample lies within half a pixel of the outline along its line; grazing lines say little.
    const double along = std::max(0.3, std::abs(f.along_row ? n.x() : n.y()));
    return {dist, 1.0 / (along * (f.along_row ? sigma_row_ : sigma_column_)), n};
  }

  // A running sum of truncated squared residuals over every stride-th sample.
  struct Tally {
    double sum = 0;
    std::size_t n = 0, in = 0;
    std::size_t next = 0;  // index of the next sample to add
  };

  // Adds the samples from tally.next up to (not including) end.
  void accumulate(const Pose& pose, std::size_t stride, std::size_t end, Tally& tally) const {
    const double clip2 = options_.clip * options_.clip;
    end = std::min(end, samples_.size());
    for (; tally.next < end; tally.next += stride, ++tally.n) {
      const Residual r = residual(samples_[tally.next], pose);
      const double z2 = r.d * r.d * r.inv * r.inv;
      if (z2 < clip2) ++tally.in;
      tally.sum += std::min(z2, clip2);
    }
  }

  static double mean(const Tally& tally, std::size_t count) {
    return count ? tally.sum / static_cast<double>(count) : INFINITY;
  }

  double score(double theta, const Vec2& t, std::size_t stride, double* inliers = nullptr) const {
    Tally tally;
    accumulate(Pose(theta, t), stride, samples_.size(), tally);
    if (inliers) *inliers = tally.n ? static_cast<double>(tally.in) / static_cast<double>(tally.n) : 0.0;
    return mean(tally, tally.n);
  }

  std::size_t size() const { return samples_.size(); }

  // Gauss–Newton over every stride-th sample, until the step is below what the pixels can tell
  // (0.001°, 0.001 mm) or the iterations run out; the clip is wider at first so that a coarse start
  // can still pull in.
  void refine(double& theta, Vec2& t, std::size_t stride, bool widen) const {
    for (int it = 0; it < options_.refine_iterations; ++it) {
      const double clip = widen && it < 3 ? 2 * options_.clip : options_.clip;
      Eigen::Matrix3d h = Eigen::Matrix3d::Identity() * 1e-9;
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      int used = 0;
      const Pose pose(theta, t);
      for (std::size_t i = 0; i < samples_.size(); i += stride) {
        const FitSample& f = samples_[i];
        const Residual r = residual(f, pose);
        if (std::abs(r.d * r.inv) > clip) continue;
        const Vec2 arm = f.p_mm - t;
        // d rises as the model turns away (−n · J·arm) or moves away (−n) from the sample.
        const Eigen::Vector3d j(-(r.normal.x() * -arm.y() + r.normal.y() * arm.x()), -r.normal.x(), -r.normal.y());
        const double w = r.inv * r.inv;
        h += w * j * j.transpose();
        b += w * r.d * j;
        ++used;
      }
      if (used < 3) return;
      const Eigen::Vector3d step = -h.ldlt().solve(b);
      theta += step[0];
      t += Vec2(step[1], step[2]);
      if (std::abs(step[0]) < 2e-5 && std::hypot(step[1], step[2]) < 1e-3) return;
    }
  }

 private:
  const ContourModel& model_;
  std::span<const FitSample> samples_;
  double k_;
  FitOptions options_;
  double sigma_row_, sigma_column_;
};

}  // namespace

PoseFit fit_pose(const ContourModel& model, std::span<const FitSample> samples, const Vec2& start_mm,
                 double magnification, const Vec2& mm_per_px, const FitOptions& options) {
  PoseFit out;
  out.position_mm = start_mm;
  out.score = INFINITY;
  if (samples.empty()) return out;
  const double period = model.part().symmetry_rad();
  Fitter fitter(model, samples, magnification, mm_per_px, options);

  const int hypotheses = std::max(1, static_cast<int>(std::round(period / options.coarse_step_rad)));
  const std::size_t stride =
      std::max<std::size_t>(1, samples.size() / static_cast<std::size_t>(std::max(1, options.coarse_samples)));
  // Branch and bound: a partial sum bounds a hypothesis's score from below (the terms are not
  // negative), so hypotheses are completed in the order of their bound over the first samples, and
  // each is dropped as soon as its bound shows it cannot enter the best two. Ties go to the lower
  // index, as in a plain scan.
  const std::size_t count = (fitter.size() + stride - 1) / stride;
  const std::size_t head = std::min(fitter.size(), stride * kBoundSamples);
  struct Hypothesis {
    Fitter::Pose pose;
    Fitter::Tally tally;
    double bound;
    int index;
  };
  std::vector<Hypothesis> coarse;
  coarse.reserve(static_cast<std::size_t>(hypotheses));
  for (int h = 0; h < hypotheses; ++h) {
    Hypothesis& c = coarse.emplace_back(Hypothesis{{h * period / hypotheses, start_mm}, {}, 0, h});
    fitter.accumulate(c.pose, stride, head, c.tally);
    c.bound = Fitter::mean(c.tally, count);
  }
  std::sort(coarse.begin(), coarse.end(), [](const Hypothesis& a, const Hypothesis& b) {
    return a.bound < b.bound || (a.bound == b.bound && a.index < b.index);
  });
  double best[2] = {INFINITY, INFINITY};
  int best_index[2] = {hypotheses, hypotheses};
  for (Hypothesis& c : coarse) {
    while (c.bound <= best[1] && c.tally.next < fitter.size()) {
      fitter.accumulate(c.pose, stride, c.tally.next + stride * kBoundSamples, c.tally);
      c.bound = Fitter::mean(c.tally, count);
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
  const double best_theta[2] = {best_index[0] * period / hypotheses, best_index[1] * period / hypotheses};
  // Each start converges on a subset of the samples and is polished on all of them.
  const std::size_t subset = std::max<std::size_t>(1, stride / 2);
  for (int c = 0; c < std::min(2, hypotheses); ++c) {
    double theta = best_theta[c];
    Vec2 t = start_mm;
    fitter.refine(theta, t, subset, true);
    fitter.refine(theta, t, 1, false);
    double inliers = 0;
    const double s = fitter.score(theta, t, 1, &inliers);
    if (s < out.score) {
      out.score = s;
      out.theta_rad = wrap_angle(theta, period);
      out.position_mm = t;
      out.inlier_fraction = inliers;
    }
  }
  return out;
}

}  // namespace workcell::vision
