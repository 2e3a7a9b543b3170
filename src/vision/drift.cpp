#include "workcell/vision/drift.hpp"

#include <fmt/core.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace workcell::vision {

namespace {

Eigen::Matrix2d rotation(double angle) { return Eigen::Rotation2Dd(angle).toRotationMatrix(); }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// A piece with `trim_mm` cut off each end (the corner it leaves, and where it is cut off), but no
// more than a quarter of it: a short piece keeps its middle half.
std::vector<Vec2> trimmed(const std::vector<Vec2>& points, double trim) {
  const double total = polyline_length_mm(points);
  const double trim_mm = std::min(trim, total / 4);
  std::vector<Vec2> out;
  double s = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2 a = points[i - 1];
    const double l = (points[i] - a).norm();
    const Vec2 u = (points[i] - a) / l;
    const double from = std::max(trim_mm, s);
    const double to = std::min(total - trim_mm, s + l);
    if (from < to) {
      if (out.empty()) out.push_back(a + (from - s) * u);
      out.push_back(a + (to - s) * u);
    }
    s += l;
  }
  return out;
}

double distance_to_polyline(const Vec2& p, const std::vector<Vec2>& line) {
  double d = INFINITY;
  for (std::size_t i = 1; i < line.size(); ++i) d = std::min(d, distance_to_segment(p, line[i - 1], line[i]));
  return d;
}

double value_at(const CurveFit& f, double x) { return f.c[0] + f.c[1] * x + f.c[2] * x * x; }

// A fit that keeps only the points near it (a neighbouring piece's points near a corner, specks, are
// not the piece's), a few times over. It starts from the predicted piece moved to the points' median
// offset, and the scale is the median absolute residual, so a minority of strays cannot pull it.
std::optional<CurveFit> robust_fit(CurveKind kind, std::span<const Vec2> points, CurveFit guess,
                                   const DriftSettings& settings, std::vector<Vec2>& kept) {
  constexpr double kMinKeep_mm = 0.75;
  std::vector<double> residual;
  for (const Vec2& p : points) residual.push_back(p.y() - value_at(guess, p.x()));
  std::nth_element(residual.begin(), residual.begin() + residual.size() / 2, residual.end());
  guess.c[0] += residual[residual.size() / 2];
  std::optional<CurveFit> fit = guess;
  for (int round = 0; round < 5; ++round) {
    residual.clear();
    for (const Vec2& p : points) residual.push_back(std::abs(p.y() - value_at(*fit, p.x())));
    auto sorted = residual;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double keep = std::max(kMinKeep_mm, 3.0 * 1.4826 * sorted[sorted.size() / 2]);
    kept.clear();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (residual[i] <= keep) kept.push_back(points[i]);
    if (static_cast<int>(kept.size()) < settings.min_points) return std::nullopt;
    fit = fit_curve(kind, kept);
    if (!fit) return std::nullopt;
  }
  return fit;
}

struct Located {
  DriftRefusal refusal;
  Vec2 point = Vec2::Zero();  // plane frame
};

// One critical point, from the boundary points near where `pose` puts its two pieces, in a frame
// whose x axis bisects the pieces' directions, so each piece is a function y(x) with slope at most 1.
Located locate(const CriticalPoint& cp, int index, const PlanePose& pose, std::span<const Vec2> boundary,
               const DriftSettings& settings) {
  const double band_mm = settings.band_mm;
  Located out;
  auto refuse = [&](DriftRefusal::Code code, double value, double limit) {
    out.refusal = {code, index, value, limit};
    return out;
  };
  const Vec2 u1 = (cp.first.points[1] - cp.first.points[0]).normalized();
  Vec2 u2 = (cp.second.points[1] - cp.second.points[0]).normalized();
  if (u1.dot(u2) < 0) u2 = -u2;
  const Vec2 bisector = (u1 + u2).normalized();
  // Local frame: origin at the predicted critical point, x along the bisector (part frame).
  const Eigen::Matrix2d to_local = rotation(-std::atan2(bisector.y(), bisector.x()));
  const Eigen::Matrix2d to_part = rotation(-pose.theta_rad);

  CurveFit fits[2];
  const OutlinePiece* pieces[2] = {&cp.first, &cp.second};
  std::vector<Vec2> selected, nominal, kept;
  for (int k = 0; k < 2; ++k) {
    const auto span = trimmed(pieces[k]->points, settings.corner_margin_mm);
    selected.clear();
    double lo = INFINITY, hi = -INFINITY;
    const Vec2 along = pieces[k]->points.back() - pieces[k]->points.front();
    for (const Vec2& w : boundary) {
      const Vec2 q = to_part * (w - pose.position_mm);
      if (span.size() < 2 || distance_to_polyline(q, span) > band_mm) continue;
      selected.push_back(to_local * (q - cp.position_mm));
      const double s = q.dot(along.normalized());
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    const int needed = settings.min_points;
    if (static_cast<int>(selected.size()) < needed)
      return refuse(DriftRefusal::Code::too_few_points, static_cast<double>(selected.size()), needed);
    if (hi - lo < settings.min_spread_mm)
      return refuse(DriftRefusal::Code::too_few_points, hi - lo, settings.min_spread_mm);
    // The piece as predicted, in the local frame: where the fit starts.
    nominal.clear();
    for (const Vec2& p : pieces[k]->points) nominal.push_back(to_local * (p - cp.position_mm));
    const auto guess = fit_curve(nominal.size() > 2 ? pieces[k]->kind : CurveKind::line, nominal);
    const auto fit = guess ? robust_fit(pieces[k]->kind, selected, *guess, settings, kept) : std::nullopt;
    if (!fit) return refuse(DriftRefusal::Code::too_few_points, static_cast<double>(kept.size()), needed);
    if (fit->rms_mm > settings.max_rms_mm)
      return refuse(DriftRefusal::Code::poor_fit, fit->rms_mm, settings.max_rms_mm);
    fits[k] = *fit;
  }
  const auto meet = intersect(fits[0], fits[1], 0.0);
  if (!meet) return refuse(DriftRefusal::Code::no_intersection, 0, 0);
  if (meet->norm() > band_mm) return refuse(DriftRefusal::Code::fits_disagree, meet->norm(), band_mm);
  out.point = pose.position_mm + rotation(pose.theta_rad) * (cp.position_mm + to_local.transpose() * *meet);
  return out;
}

}  // namespace

std::optional<DriftPlan> plan_drift(const std::vector<CriticalPoint>& points, const WristCameraConfig& camera,
                                    double margin_mm) {
  // In the part frame the window is the field of view about M, turned by the mount angle.
  // Candidates for M: each critical point and the midpoint of each pair.
  std::optional<DriftPlan> best;
  double best_spread = 0;
  for (std::size_t a = 0; a < points.size(); ++a)
    for (std::size_t b = a; b < points.size(); ++b) {
      DriftPlan plan;
      plan.calibrating_point_mm = (points[a].position_mm + points[b].position_mm) / 2;
      const PlanePose window{plan.calibrating_point_mm, camera.mount_angle_rad};
      const auto inside = [&](const Vec2& p) { return camera.inside(window, p, margin_mm); };
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (!inside(points[i].position_mm)) continue;
        CriticalPoint cut = points[i];
        for (OutlinePiece* piece : {&cut.first, &cut.second}) {
          const auto out = std::find_if_not(piece->points.begin() + 1, piece->points.end(), inside);
          if (out != piece->points.end()) {
            // Where the piece leaves the window, to 0.1 mm.
            Vec2 in = *(out - 1), beyond = *out;
            while ((beyond - in).norm() > 0.1) (inside((in + beyond) / 2) ? in : beyond) = (in + beyond) / 2;
            piece->points.erase(out, piece->points.end());
            piece->points.push_back(in);
          }
        }
        if (polyline_length_mm(cut.first.points) < kMinPieceLength_mm ||
            polyline_length_mm(cut.second.points) < kMinPieceLength_mm)
          continue;
        plan.indices.push_back(static_cast<int>(i));
        plan.points.push_back(std::move(cut));
      }
      if (plan.points.size() < 2) continue;
      double spread = 0;
      for (const auto& p : plan.points)
        for (const auto& q : plan.points) spread = std::max(spread, (p.position_mm - q.position_mm).norm());
      if (!best || plan.points.size() > best->points.size() ||
          (plan.points.size() == best->points.size() && spread > best_spread + 1e-9)) {
        best = std::move(plan);
        best_spread = spread;
      }
    }
  return best;
}

std::string describe(const DriftRefusal& r) {
  using C = DriftRefusal::Code;
  switch (r.code) {
    case C::none: return "drift measured";
    case C::too_few_critical_points: return "the window cannot hold two of the part's critical points";
    case C::outside_window:
      return fmt::format("critical point {} or its outline lies outside the wrist camera's window", r.point);
    case C::too_few_points:
      return fmt::format(
          "critical point {}: a piece of outline had {:.1f} boundary points or mm of spread, {:.1f} needed", r.point,
          r.value, r.limit);
    case C::poor_fit:
      return fmt::format("critical point {}: a fit's rms residual {:.2f} mm exceeds {:.2f} mm", r.point, r.value,
                         r.limit);
    case C::no_intersection: return fmt::format("critical point {}: its two fitted pieces do not meet", r.point);
    case C::fits_disagree:
      return fmt::format(
          "critical point {}: located {:.2f} mm from where the fits and the part's shape agree ({:.2f} allowed)",
          r.point, r.value, r.limit);
  }
  return "unknown";
}

DriftEstimator::DriftEstimator(const Part& part, const WristCameraConfig& camera, DriftSettings settings)
    : camera_(camera),
      settings_(settings),
      critical_(find_critical_points(part)),
      plan_(plan_drift(critical_, camera, settings.plan_margin_mm)),
      outline_(part, 0.5, settings.capture_mm) {}

PlanePose DriftEstimator::aiming_effector(const PlanePose& primary) const {
  const Vec2 m = plan_ ? plan_->calibrating_point_mm : Vec2::Zero();
  return camera_.effector_aiming_at(primary.position_mm + rotation(primary.theta_rad) * m, primary.theta_rad);
}

PlanePose DriftEstimator::register_outline(const PlanePose& start, std::span<const Vec2> boundary) const {
  // Gauss–Newton on (x, y, θ) of Σ ρ(d(q_i)), q_i = R(−θ)(w_i − x) the boundary points in the part
  // frame and d the outline's signed distance; points beyond the field's band say nothing, and a
  // Huber weight (1 mm) keeps the strays of a partial view from pulling.
  PlanePose pose = start;
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const Eigen::Matrix2d to_part = rotation(-pose.theta_rad);
    for (const Vec2& w : boundary) {
      const Vec2 q = to_part * (w - pose.position_mm);
      Vec2 gradient;
      const double d = outline_.distance(q, gradient);
      if (std::abs(d) >= settings_.capture_mm - 1e-9) continue;
      const Vec2 dx = -(to_part.transpose() * gradient);                           // ∂d/∂x
      const Eigen::Vector3d j(dx.x(), dx.y(), gradient.dot(Vec2(q.y(), -q.x())));  // and ∂d/∂θ
      const double weight = std::abs(d) <= 1.0 ? 1.0 : 1.0 / std::abs(d);
      h += weight * j * j.transpose();
      g += weight * j * d;
    }
    if (h.trace() == 0) break;
    const Eigen::Vector3d step = -(h + 1e-9 * h.trace() * Eigen::Matrix3d::Identity()).ldlt().solve(g);
    pose.position_mm += step.head<2>();
    pose.theta_rad += step[2];
    if (step.head<2>().norm() < 1e-4 && std::abs(step[2]) < 1e-6) break;
  }
  return pose;
}

DriftEstimate DriftEstimator::estimate(const PlanePose& primary, const PlanePose& effector,
                                       std::span<const Vec2> boundary) const {
  DriftEstimate est;
  if (!plan_) {
    est.refusal = {DriftRefusal::Code::too_few_critical_points, -1, 0, 2};
    return est;
  }
  const PlanePose window = camera_.window(effector);
  const Eigen::Matrix2d r_theta = rotation(primary.theta_rad);
  for (std::size_t j = 0; j < plan_->points.size(); ++j) {
    const auto& cp = plan_->points[j];
    const auto inside = [&](const Vec2& p) {
      return camera_.inside(window, primary.position_mm + r_theta * p, settings_.window_margin_mm);
    };
    if (!inside(cp.position_mm) || !std::all_of(cp.first.points.begin(), cp.first.points.end(), inside) ||
        !std::all_of(cp.second.points.begin(), cp.second.points.end(), inside)) {
      est.refusal = {DriftRefusal::Code::outside_window, plan_->indices[j], 0, settings_.window_margin_mm};
      return est;
    }
  }

  PlanePose pose = register_outline(primary, boundary);
  for (int pass = 0; pass < 2; ++pass) {
    est.located_mm.clear();
    for (std::size_t j = 0; j < plan_->points.size(); ++j) {
      const Located l = locate(plan_->points[j], plan_->indices[j], pose, boundary, settings_);
      if (l.refusal.code != DriftRefusal::Code::none) {
        est.refusal = l.refusal;
        return est;
      }
      est.located_mm.push_back(l.point);
    }
    // In the workpiece frame of the primary pose: r'_i = R(Δθ)·r_i + Δr_θ (I.14). Δθ by atan2 of the
    // summed cross and dot products of the points about their mean, which for two points a, b is
    // (I.20)–(I.23) solved without losing the sign; Δr_θ from the means (I.24, over all points;
    // docs/errata.md 12, 13, 17).
    const std::size_t n = plan_->points.size();
    Vec2 mean_model = Vec2::Zero(), mean_found = Vec2::Zero();
    std::vector<Vec2> found(n);
    for (std::size_t j = 0; j < n; ++j) {
      found[j] = r_theta.transpose() * (est.located_mm[j] - primary.position_mm);
      mean_model += plan_->points[j].position_mm / static_cast<double>(n);
      mean_found += found[j] / static_cast<double>(n);
    }
    double sin_sum = 0, cos_sum = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const Vec2 r = plan_->points[j].position_mm - mean_model;
      const Vec2 r_found = found[j] - mean_found;
      sin_sum += cross(r, r_found);
      cos_sum += r.dot(r_found);
    }
    est.rotation_rad = std::atan2(sin_sum, cos_sum);
    est.workpiece_translation_mm = mean_found - rotation(est.rotation_rad) * mean_model;
    est.translation_mm = r_theta * est.workpiece_translation_mm;  // (I.25)
    pose = est.corrected(primary);
  }
  for (std::size_t j = 0; j < plan_->points.size(); ++j) {
    const Vec2 expected = pose.position_mm + rotation(pose.theta_rad) * plan_->points[j].position_mm;
    const double off = (est.located_mm[j] - expected).norm();
    if (off > settings_.max_disagreement_mm) {
      est.refusal = {DriftRefusal::Code::fits_disagree, plan_->indices[j], off, settings_.max_disagreement_mm};
      return est;
    }
  }
  return est;
}

PlanePose compensation(const PlanePose& aiming_effector, const PlanePose& primary, const DriftEstimate& drift) {
  // r'_e = −r_w − r_p + Δr_r (I.13), here as the target (the drifted centroid) minus the aiming pose.
  const PlanePose target = drift.corrected(primary);
  return {target.position_mm - aiming_effector.position_mm, target.theta_rad - aiming_effector.theta_rad};
}

}  // namespace workcell::vision
