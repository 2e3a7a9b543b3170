#pragma once
// Critical points of a part (thesis appendix I.4): points where two pieces of its outline meet, each
// piece a straight line or a curve. A *physical* critical point is a corner of the outline; a
// *virtual* one is where two straight pieces would meet if a short piece between them (a chamfer, a
// fillet) were not there (figs. I.2a, I.2b). In an image, each piece is fitted by least squares to
// the silhouette's boundary points — a line (I.1, I.2) or a second-order polynomial (I.4–I.7) — and
// the critical point is their intersection (I.3, I.8, I.10), the root nearest the prediction where
// there are two. docs/wrist_camera.md.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "workcell/vision/parts.hpp"

namespace workcell::vision {

enum class CurveKind { line, polynomial };

// One piece of outline as it leaves a critical point: its kind and its points in the part frame (mm),
// from the critical point outward, at most kMaxPieceLength_mm of it (a curve: no more than it takes
// to turn kMaxCurveTurn_rad, so a second-order polynomial describes it).
struct OutlinePiece {
  CurveKind kind = CurveKind::line;
  std::vector<Vec2> points;
};

struct CriticalPoint {
  Vec2 position_mm;  // part frame
  bool physical = true;
  OutlinePiece first, second;
};

inline constexpr double kMaxPieceLength_mm = 40.0;
inline constexpr double kMaxCurveTurn_rad = 0.6;
inline constexpr double kMinCornerAngle_rad = 0.5;  // two pieces meeting more nearly straight do not locate a point
inline constexpr double kMinPieceLength_mm = 6.0;   // shorter pieces cannot be fitted; they may hide a virtual point
inline constexpr double kMaxVirtualGap_mm = 6.0;    // the longest chamfer or fillet a virtual point bridges

// The critical points of a part, found from its true outline: every corner between two pieces long
// enough to fit that meet at kMinCornerAngle_rad or more, and every virtual point across a short piece
// between two straight ones.
std::vector<CriticalPoint> find_critical_points(const Part& part);

double polyline_length_mm(std::span<const Vec2> points);

// y = c0 + c1·x (+ c2·x²) in a local frame, fitted by least squares; rms residual in mm.
struct CurveFit {
  CurveKind kind = CurveKind::line;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double rms_mm = 0.0;
  int points = 0;
};
// (I.2) for a line, (I.6)/(I.7) for a polynomial, as a least-squares problem (Eigen's QR: the
// normal equations of (I.6) lose digits when x is far from 0). Needs at least 2 (line) or 3 points.
std::optional<CurveFit> fit_curve(CurveKind kind, std::span<const Vec2> points);

// Where two fitted curves (same local frame) meet: (I.3), (I.8) or (I.10); of two roots the one
// nearest x_near. Nothing when they do not meet (parallel lines, no real root).
std::optional<Vec2> intersect(const CurveFit& a, const CurveFit& b, double x_near);

}  // namespace workcell::vision
