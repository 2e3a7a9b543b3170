#include "workcell/vision/critical_points.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace workcell::vision {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double turn(const Vec2& from, const Vec2& to) { return std::atan2(cross(from, to), from.dot(to)); }

// The true outline's segments joined end to end into closed loops of vertices.
std::vector<std::vector<Vec2>> loops_of(const std::vector<Segment>& segments) {
  std::vector<std::vector<Vec2>> loops;
  std::vector<bool> used(segments.size(), false);
  for (std::size_t start = 0; start < segments.size(); ++start) {
    if (used[start]) continue;
    std::vector<Vec2> loop;
    std::size_t at = start;
    while (!used[at]) {
      used[at] = true;
      loop.push_back(segments[at].a);
      const Vec2& end = segments[at].b;
      std::size_t next = at;
      for (std::size_t j = 0; j < segments.size(); ++j)
        if (!used[j] && (segments[j].a - end).norm() < 1e-7) {
          next = j;
          break;
        }
      if (next == at) break;
      at = next;
    }
    // Split points on straight edges (where outlines crossed) are not corners.
    std::vector<Vec2> merged;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec2& prev = loop[(i + loop.size() - 1) % loop.size()];
      const Vec2& next = loop[(i + 1) % loop.size()];
      if (std::abs(turn(loop[i] - prev, next - loop[i])) > 1e-9) merged.push_back(loop[i]);
    }
    if (merged.size() >= 3) loops.push_back(std::move(merged));
  }
  return loops;
}

// Pieces of a loop: runs of segments that turn gently (the chords of one arc), or single straight
// edges. Each is the list of its vertices, first to last.
std::vector<std::vector<Vec2>> pieces_of(const std::vector<Vec2>& loop) {
  constexpr double kBreakTurn_rad = 0.35;
  const std::size_t n = loop.size();
  auto segment = [&](std::size_t i) -> Vec2 { return loop[(i + 1) % n] - loop[i % n]; };
  auto breaks_at = [&](std::size_t i) {  // between segment i − 1 and segment i
    const Vec2 a = segment(i + n - 1);
    const Vec2 b = segment(i);
    // A straight edge running tangentially into an arc: a long segment beside the arc's short chords.
    const double longer = std::max(a.norm(), b.norm());
    const bool tangent_join = longer > 4.0 && longer > 3.0 * std::min(a.norm(), b.norm());
    return std::abs(turn(a, b)) > kBreakTurn_rad || tangent_join;
  };
  std::size_t first = 0;
  while (first < n && !breaks_at(first)) ++first;
  if (first == n) return {};  // one smooth closed curve (a disc, a hole): no corner on it
  std::vector<std::vector<Vec2>> pieces;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (first + k) % n;
    if (breaks_at(i)) pieces.push_back({loop[i]});
    pieces.back().push_back(loop[(i + 1) % n]);
  }
  return pieces;
}

// A piece as it leaves its first vertex (its last when reversed), cut to what one line or
// polynomial describes.
OutlinePiece leaving(const std::vector<Vec2>& piece, bool reversed) {
  std::vector<Vec2> p = piece;
  if (reversed) std::reverse(p.begin(), p.end());
  OutlinePiece out;
  out.kind = p.size() == 2 ? CurveKind::line : CurveKind::polynomial;
  out.points.push_back(p[0]);
  double length = 0;
  const Vec2 start_direction = p[1] - p[0];
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Vec2 step = p[i] - p[i - 1];
    if (std::abs(turn(start_direction, step)) > kMaxCurveTurn_rad) break;
    if (length + step.norm() > kMaxPieceLength_mm) {
      out.points.push_back(p[i - 1] + step * ((kMaxPieceLength_mm - length) / step.norm()));
      break;
    }
    length += step.norm();
    out.points.push_back(p[i]);
  }
  return out;
}

// The angle at which two pieces leaving a point meet, as lines: in [0, π/2].
double line_angle(const Vec2& a, const Vec2& b) {
  const double t = std::abs(turn(a, b));
  return std::min(t, std::numbers::pi - t);
}

}  // namespace

std::vector<CriticalPoint> find_critical_points(const Part& part) {
  std::vector<CriticalPoint> found;
  for (const auto& loop : loops_of(part.boundary())) {
    const auto pieces = pieces_of(loop);
    const std::size_t n = pieces.size();
    for (std::size_t k = 0; k < n; ++k) {
      const auto& a = pieces[k];
      const auto& b = pieces[(k + 1) % n];
      if (polyline_length_mm(a) < kMinPieceLength_mm) continue;
      const OutlinePiece back = leaving(a, true);
      if (polyline_length_mm(b) >= kMinPieceLength_mm) {
        const OutlinePiece ahead = leaving(b, false);
        if (line_angle(back.points[1] - back.points[0], ahead.points[1] - ahead.points[0]) >= kMinCornerAngle_rad)
          found.push_back({b.front(), true, back, ahead});
        continue;
      }
      // A short piece b between a and c: the virtual point where the lines a and c meet (fig. I.2b).
      const auto& c = pieces[(k + 2) % n];
      if (polyline_length_mm(b) > kMaxVirtualGap_mm || polyline_length_mm(c) < kMinPieceLength_mm || a.size() != 2 ||
          c.size() != 2)
        continue;
      const Vec2 da = a[1] - a[0];
      const Vec2 dc = c[1] - c[0];
      if (line_angle(da, dc) < kMinCornerAngle_rad) continue;
      const double t = cross(c[0] - a[0], dc) / cross(da, dc);
      found.push_back({a[0] + t * da, false, back, leaving(c, false)});
    }
  }
  return found;
}

double polyline_length_mm(std::span<const Vec2> points) {
  double l = 0;
  for (std::size_t i = 1; i < points.size(); ++i) l += (points[i] - points[i - 1]).norm();
  return l;
}

std::optional<CurveFit> fit_curve(CurveKind kind, std::span<const Vec2> points) {
  const int terms = kind == CurveKind::line ? 2 : 3;
  const int n = static_cast<int>(points.size());
  if (n < terms) return std::nullopt;
  Eigen::MatrixXd a(n, terms);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const double x = points[i].x();
    a(i, 0) = 1.0;
    a(i, 1) = x;
    if (terms == 3) a(i, 2) = x * x;
    y(i) = points[i].y();
  }
  const auto qr = a.colPivHouseholderQr();
  if (qr.rank() < terms) return std::nullopt;  // the points do not spread along x
  const Eigen::VectorXd c = qr.solve(y);
  CurveFit fit;
  fit.kind = kind;
  fit.c.head(terms) = c;
  fit.rms_mm = std::sqrt((a * c - y).squaredNorm() / n);
  fit.points = n;
  return fit;
}

std::optional<Vec2> intersect(const CurveFit& a, const CurveFit& b, double x_near) {
  // a(x) − b(x) = d2·x² + d1·x + d0 = 0: (I.3) when both are lines, (I.8) two polynomials, (I.10) one each.
  const Eigen::Vector3d d = a.c - b.c;
  double x;
  if (std::abs(d[2]) < 1e-12 * (1.0 + std::abs(d[1]))) {
    if (std::abs(d[1]) < 1e-12) return std::nullopt;  // parallel lines
    x = -d[0] / d[1];
  } else {
    const double discriminant = d[1] * d[1] - 4.0 * d[2] * d[0];
    if (discriminant < 0) return std::nullopt;
    // The two roots without cancellation: q = −(d1 + sign(d1)·√D)/2, x = q/d2 or d0/q.
    const double q = -0.5 * (d[1] + std::copysign(std::sqrt(discriminant), d[1]));
    const double r1 = q / d[2];
    const double r2 = q != 0.0 ? d[0] / q : r1;
    x = std::abs(r1 - x_near) <= std::abs(r2 - x_near) ? r1 : r2;
  }
  return Vec2(x, a.c[0] + a.c[1] * x + a.c[2] * x * x);
}

}  // namespace workcell::vision
