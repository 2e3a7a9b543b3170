#include "workcell/vision/analysis.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace workcell::vision {

Method parse_method(std::string_view name) {
  if (name == "lut") return Method::lut;
  if (name == "fit") return Method::fit;
  throw std::invalid_argument(fmt::format("unknown orientation method '{}' (expected lut or fit)", name));
}

std::string_view to_string(Method method) { return method == Method::lut ? "lut" : "fit"; }

std::string_view to_string(RefusalReason reason) {
  switch (reason) {
    case RefusalReason::touches_window_edge: return "touches_window_edge";
    case RefusalReason::parts_touching: return "parts_touching";
    case RefusalReason::too_noisy: return "too_noisy";
    case RefusalReason::incomplete: return "incomplete";
    case RefusalReason::no_part: return "no_part";
  }
  return "?";
}

void AnalysisConfig::validate() const {
  auto fail = [](const char* field, const char* why) {
    throw std::invalid_argument(fmt::format("analysis {}: {}", field, why));
  };
  if (!(lut_resolution_deg >= 1 && lut_resolution_deg <= 10)) fail("lut_resolution_deg", "must be in [1, 10]");
  if (lut_parameters < 1 || lut_parameters > kRectangleParameters) fail("lut_parameters", "must be in [1, 6]");
  if (!(min_blob_area_mm2 >= 0)) fail("min_blob_area_mm2", "must not be negative");
  if (!(max_noise_fraction >= 0 && max_noise_fraction <= 1)) fail("max_noise_fraction", "must be in [0, 1]");
  if (!(area_tolerance > 0 && area_tolerance < 1)) fail("area_tolerance", "must be in (0, 1)");
  if (!(unknown_score > 0)) fail("unknown_score", "must be positive");
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1)) fail("min_inlier_fraction", "must be in [0, 1]");
  if (!(fit.coarse_step_rad > 0)) fail("fit.coarse_step_rad", "must be positive");
  if (fit.coarse_samples < 1) fail("fit.coarse_samples", "must be positive");
  if (fit.refine_iterations < 1) fail("fit.refine_iterations", "must be positive");
  if (!(fit.clip > 0)) fail("fit.clip", "must be positive");
}

Analyzer::Analyzer(PartsLibrary library, ImageGeometry geometry, AnalysisConfig config, double camera_height_mm)
    : library_(std::make_shared<const PartsLibrary>(std::move(library))),
      geometry_(geometry),
      config_(config),
      labeller_({geometry.width, geometry.frame_rows, true, true}) {
  config_.validate();
  if (!(geometry.mm_per_px.x() > 0 && geometry.mm_per_px.y() > 0))
    throw std::invalid_argument("image scale (mm per pixel) must be positive");
  for (const auto& part : library_->parts()) {
    const double k =
        std::isfinite(camera_height_mm) ? camera_height_mm / (camera_height_mm - part.thickness_mm()) : 1.0;
    if (!(k > 0)) throw std::invalid_argument(fmt::format("part '{}' is thicker than the camera is high", part.name()));
    magnification_.push_back(k);
    models_.emplace_back(part);
    if (config_.method == Method::lut)
      tables_.emplace_back(part, geometry.mm_per_px, config_.lut_resolution_deg * std::numbers::pi / 180.0, k);
  }
}

void Analyzer::begin() { labeller_.reset(); }

void Analyzer::add(const BinaryImage& frame) { labeller_.add(frame); }

Analysis Analyzer::analyze(const BinaryImage& image) {
  begin();
  add(image);
  return finish(false);
}

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// The convex hull of the pixel squares' outline corners, counter-clockwise in a y-up sense,
// starting at the least (x, y). `left` and `right` hold each level's outermost two corners (x; none
// where left > right), level l at y = (top + l) · sy.
//
// Andrew's monotone chain over the corners in order of y and, at equal y, of decreasing x (the
// lexicographic order of the plane turned by a right angle, which leaves every turn's sense as it
// was): the first pass runs down the right side, the second back up the left. A level's inner corner
// on either pass (its left corner going down, its right going back up) is the turn's exact sign away
// from being dropped by the next level's corner, and drops nothing: it is left out, which halves the
// passes and leaves the hull bit for bit what the full chain gives.
std::vector<Vec2> hull(const std::vector<double>& left, const std::vector<double>& right, double top, double sy) {
  std::vector<std::size_t> levels;
  for (std::size_t l = 0; l < left.size(); ++l)
    if (left[l] <= right[l]) levels.push_back(l);
  if (levels.empty()) return {};
  auto corner = [&](double x, std::size_t l) { return Vec2(x, (top + static_cast<double>(l)) * sy); };
  std::vector<Vec2> h(2 * levels.size() + 2);
  std::size_t k = 0;
  auto push = [&](const Vec2& p, std::size_t bottom) {
    while (k >= bottom + 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  };
  const std::size_t first = levels.front();
  const std::size_t last = levels.back();
  for (const std::size_t l : levels) push(corner(right[l], l), 0);
  if (left[last] < right[last]) push(corner(left[last], last), 0);
  const std::size_t bottom = k - 1;
  for (std::size_t i = levels.size() - 1; i-- > 0;) push(corner(left[levels[i]], levels[i]), bottom);
  if (left[first] < right[first]) push(corner(right[first], first), bottom);
  h.resize(k - 1);  // the last is the first again
  const auto least = std::min_element(h.begin(), h.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::rotate(h.begin(), least, h.end());
  return h;
}

// The least-area rectangle around a convex polygon has a side along one of its edges. Rotating
// calipers: as the edge turns counter-clockwise, the corners farthest along it, farthest from it and
// least along it only move forward, so each is found by walking on from where it was (the polygon's
// projections rise to one extreme and fall to the other); the polygon lies on the edge's inner side,
// so the nearest to it is one of its ends. Each extreme is the projection of one corner, the value
// a scan of all corners would find.
Rectangle least_area_rectangle(const std::vector<Vec2>& h) {
  Rectangle best;
  double best_area = INFINITY;
  const std::size_t n = h.size();
  auto next = [n](std::size_t i) { return i + 1 == n ? 0 : i + 1; };
  // Walks j on while the next corner projects no less (further along `dir` times `sense`).
  auto walk = [&](std::size_t j, const Vec2& dir, double sense) {
    for (std::size_t steps = 0; steps < n && sense * h[next(j)].dot(dir) >= sense * h[j].dot(dir); ++steps) j = next(j);
    return j;
  };
  bool started = false;  // the first edge's extremes are walked to from its end, one after another
  std::size_t far_u = 0, far_n = 0, near_u = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e = h[next(i)] - h[i];
    if (e.norm() == 0) continue;
    const Vec2 u = e.normalized();
    const Vec2 normal(-u.y(), u.x());
    far_u = walk(started ? far_u : next(i), u, 1);
    far_n = walk(started ? far_n : far_u, normal, 1);
    near_u = walk(started ? near_u : far_n, u, -1);
    started = true;
    const double lo_u = h[near_u].dot(u), hi_u = h[far_u].dot(u);
    const double lo_n = std::min(h[i].dot(normal), h[next(i)].dot(normal)), hi_n = h[far_n].dot(normal);
    const double area = (hi_u - lo_u) * (hi_n - lo_n);
    if (area < best_area) {
      best_area = area;
      best.size_mm = Vec2(hi_u - lo_u, hi_n - lo_n);
      best.centre_mm = u * (lo_u + hi_u) / 2 + normal * (lo_n + hi_n) / 2;
      best.angle_rad = wrap_angle(std::atan2(u.y(), u.x()), std::numbers::pi);
    }
  }
  return best;
}

}  // namespace

void Analyzer::describe(const Blob& blob, Sighting& s) const {
  const double sx = geometry_.mm_per_px.x();
  const double sy = geometry_.mm_per_px.y();
  const auto& m = blob.sums;
  const double n = static_cast<double>(m.n);
  const double mx = static_cast<double>(m.sx) / n;
  const double my = static_cast<double>(m.sy) / n;
  const double pixel_area = sx * sy;
  s.blob = blob;
  s.area_mm2 = n * pixel_area;
  s.centroid_mm = Vec2((mx + 0.5) * sx, (my + 0.5) * sy);
  // Central moments of the pixel squares: the point-mass sums plus each square's own n/12.
  s.moments.xx = pixel_area * sx * sx * (static_cast<double>(m.sxx) - mx * static_cast<double>(m.sx) + n / 12);
  s.moments.yy = pixel_area * sy * sy * (static_cast<double>(m.syy) - my * static_cast<double>(m.sy) + n / 12);
  s.moments.xy = pixel_area * sx * sy * (static_cast<double>(m.sxy) - mx * static_cast<double>(m.sy));
  s.principal_axis_rad = wrap_angle(0.5 * std::atan2(2 * s.moments.xy, s.moments.xx - s.moments.yy), std::numbers::pi);
  const Vec2 lo(blob.left.index * sx, blob.top.index * sy);
  const Vec2 hi((blob.right.index + 1) * sx, (blob.bottom.index + 1) * sy);
  s.bounding = {(lo + hi) / 2, hi - lo, 0.0};
  s.parameters = rectangle_parameters(blob, geometry_.mm_per_px);
  // The pixel squares' corners on the outline: of those on one row boundary (a level), only the
  // outermost two can be on the hull. Listed level by level, they need no sort.
  const std::size_t levels = static_cast<std::size_t>(blob.bottom.index - blob.top.index) + 2;
  std::vector<double> left(levels, INFINITY), right(levels, -INFINITY);
  // A row's crossings come one after another: their extremes are kept in registers and stored into
  // the row's two levels once the row ends (updating the levels per crossing read back, as a pair,
  // what the crossing before had just stored: a stall at every sample).
  std::size_t row = levels;  // the row's top level; none yet
  double row_left = INFINITY, row_right = -INFINITY;
  auto store_row = [&] {
    if (row == levels) return;
    for (std::size_t l = row; l <= row + 1; ++l) {
      left[l] = std::min(left[l], row_left);
      right[l] = std::max(right[l], row_right);
    }
  };
  for (std::uint32_t i = blob.edge_begin; i < blob.edge_end; ++i) {
    const EdgeSample& e = components_.edges[i];
    if (!e.along_row) continue;
    const double x = e.x2 * sx / 2;
    const std::size_t level = static_cast<std::size_t>((e.y2 - 1) / 2 - blob.top.index);
    if (level != row) {
      store_row();
      row = level;
      row_left = x;
      row_right = x;
    } else {
      row_left = std::min(row_left, x);
      row_right = std::max(row_right, x);
    }
  }
  store_row();
  s.circumscribing = least_area_rectangle(hull(left, right, blob.top.index, sy));
}

void Analyzer::identify(const Blob& blob, Sighting& s) {
  const Vec2 scale = geometry_.mm_per_px;
  samples_.clear();
  for (std::uint32_t i = blob.edge_begin; i < blob.edge_end; ++i) {
    const EdgeSample& e = components_.edges[i];
    samples_.push_back({Vec2(e.x2 * scale.x() / 2, e.y2 * scale.y() / 2), e.along_row});
  }
  const auto& parts = library_->parts();
  struct Candidate {
    std::size_t part;
    PoseFit fit;
    bool accepted;
  };
  std::vector<Candidate> fitted;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const double expected = parts[k].area_mm2() * magnification_[k] * magnification_[k];
    if (std::abs(s.area_mm2 / expected - 1) > config_.area_tolerance) continue;
    const PoseFit fit =
        fit_pose(models_[k], samples_, s.centroid_mm, s.principal_axis_rad, magnification_[k], scale, config_.fit);
    fitted.push_back(
        {k, fit, fit.score <= config_.unknown_score && fit.inlier_fraction >= config_.min_inlier_fraction});
  }
  // Posterior over every fitted part and "unknown" (scored at the threshold).
  const double independent = static_cast<double>(samples_.size()) / 4;
  auto log_likelihood = [&](double score) { return -independent * score / 2; };
  double top = log_likelihood(config_.unknown_score);
  for (const auto& c : fitted) top = std::max(top, log_likelihood(c.fit.score));
  double total = std::exp(log_likelihood(config_.unknown_score) - top);
  for (const auto& c : fitted) total += std::exp(log_likelihood(c.fit.score) - top);
  auto posterior = [&](double score) { return std::exp(log_likelihood(score) - top) / total; };

  const Candidate* winner = nullptr;
  for (const auto& c : fitted)
    if (c.accepted && (winner == nullptr || c.fit.score < winner->fit.score)) winner = &c;
  if (winner == nullptr) {
    s.identity = "unknown";
    s.part_index = -1;
    s.confidence = posterior(config_.unknown_score);
    s.theta_rad = s.principal_axis_rad;
    s.symmetry_rad = std::numbers::pi;
    s.fit_score = INFINITY;
    for (const auto& c : fitted) s.fit_score = std::min(s.fit_score, c.fit.score);
    return;
  }
  const Part& part = parts[winner->part];
  s.identity = part.name();
  s.part_index = static_cast<int>(winner->part);
  s.confidence = posterior(winner->fit.score);
  s.symmetry_rad = part.symmetry_rad();
  s.fit_score = winner->fit.score;
  s.theta_rad = config_.method == Method::fit
                    ? winner->fit.theta_rad
                    : wrap_angle(tables_[winner->part].match(s.parameters, config_.lut_parameters).theta_rad,
                                 part.symmetry_rad());
}

Analysis Analyzer::finish(bool frames_ran_out) {
  labeller_.finish(components_);
  Analysis out;
  out.rows = labeller_.rows();
  const double pixel_area = geometry_.mm_per_px.x() * geometry_.mm_per_px.y();
  std::int64_t speck_pixels = 0;
  std::int64_t blob_pixels = 0;
  for (const auto& b : components_.blobs)
    (static_cast<double>(b.sums.n) * pixel_area < config_.min_blob_area_mm2 ? speck_pixels : blob_pixels) += b.sums.n;
  const std::int64_t background = static_cast<std::int64_t>(out.rows) * geometry_.width - blob_pixels;
  out.noise_fraction = background > 0 ? static_cast<double>(speck_pixels) / static_cast<double>(background) : 0.0;
  const bool noisy = out.noise_fraction > config_.max_noise_fraction;
  // Formatted only when an image is refused as noisy: most are not.
  auto noise_detail = [&] {
    return fmt::format("{:.2f} % of the background pixels are specks (limit {:.2f} %)", 100 * out.noise_fraction,
                       100 * config_.max_noise_fraction);
  };

  double largest = 0;
  for (std::size_t k = 0; k < library_->parts().size(); ++k)
    largest = std::max(largest, library_->parts()[k].area_mm2() * magnification_[k] * magnification_[k]);
  largest *= 1 + config_.area_tolerance;

  for (const auto& b : components_.blobs) {
    const double area = static_cast<double>(b.sums.n) * pixel_area;
    if (area < config_.min_blob_area_mm2) continue;
    Sighting s;
    describe(b, s);
    auto refuse = [&](RefusalReason reason, std::string detail) {
      out.refusals.push_back({reason, std::move(detail), s.centroid_mm, s.area_mm2});
    };
    if (noisy) {
      refuse(RefusalReason::too_noisy, noise_detail());
    } else if (b.touches_side || b.touches_top) {
      refuse(RefusalReason::touches_window_edge, b.touches_side
                                                     ? "the silhouette reaches the left or right edge of the window"
                                                     : "the silhouette reaches the top edge of the window");
    } else if (b.touches_bottom) {
      if (frames_ran_out)
        refuse(
            RefusalReason::incomplete,
            fmt::format("the silhouette still reaches the last row after {} rows, and the frames ran out", out.rows));
      else
        refuse(RefusalReason::touches_window_edge, "the silhouette reaches the bottom edge of the window");
    } else if (area > largest) {
      refuse(RefusalReason::parts_touching,
             fmt::format("area {:.0f} mm² exceeds that of every library part: parts touching or overlapping", area));
    } else {
      identify(b, s);
      out.parts.push_back(std::move(s));
    }
  }
  if (out.parts.empty() && out.refusals.empty())
    out.refusals.push_back({noisy ? RefusalReason::too_noisy : RefusalReason::no_part,
                            noisy ? noise_detail() : "no silhouette larger than a speck in the image"});
  return out;
}

}  // namespace workcell::vision
