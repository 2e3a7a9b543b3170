#pragma once
// The drift of a part since the primary image (thesis appendix I.5): with the effector turned to the
// part's orientation θ and the wrist camera's window centred on the calibrating position M, the
// critical points are located again in the secondary image; their displacement from where the
// primary pose puts them gives the orientation drift Δθ (I.18–I.23) and the translation drift
// (I.24, I.25), and the compensation vector (I.13) takes the effector from the aiming pose to the
// drifted part. docs/wrist_camera.md; the departures from the printed equations: docs/errata.md.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "workcell/vision/critical_points.hpp"
#include "workcell/vision/orientation.hpp"
#include "workcell/vision/wrist_camera.hpp"

namespace workcell::vision {

struct DriftSettings {
  double capture_mm = 10.0;          // the coarse registration uses boundary points this near the outline
  double band_mm = 1.5;              // a piece's points lie this near it where the registration puts it
  double plan_margin_mm = 10.0;      // room the plan leaves in the window for the drift
  double corner_margin_mm = 2.0;     // points this near a corner are left out (the pixels round it)
  int min_points = 12;               // per fitted piece
  double min_spread_mm = 5.0;        // the points of a piece must spread this far along it
  double max_rms_mm = 0.6;           // a fit's rms residual
  double max_disagreement_mm = 1.5;  // a located point from where the rigid drift puts it
  double window_margin_mm = 2.0;     // the predicted pieces must lie this far inside the window
};

// Which critical points one secondary image locates, and where the window is centred: M in the part
// frame (the thesis's r_p). The window turns with the part (the effector is turned to θ).
struct DriftPlan {
  std::vector<int> indices;           // which of the part's critical points
  std::vector<CriticalPoint> points;  // those, each piece cut to what the window holds
  Vec2 calibrating_point_mm = Vec2::Zero();
};
// The window position holding the most critical points, each with at least kMinPieceLength_mm of
// both its pieces `margin_mm` inside, and of those the widest spread; nothing when none holds two.
std::optional<DriftPlan> plan_drift(const std::vector<CriticalPoint>& points, const WristCameraConfig& camera,
                                    double margin_mm);

struct DriftRefusal {
  enum class Code {
    none,
    too_few_critical_points,  // the part has fewer than two the window can hold
    outside_window,           // a critical point or its pieces fall outside the window
    too_few_points,           // a piece had too few boundary points, or they did not spread
    poor_fit,                 // a piece's points are not a line or a polynomial
    no_intersection,          // the two fits of a critical point do not meet
    fits_disagree,            // the located points are not the part's, rigidly moved
  };
  Code code = Code::none;
  int point = -1;  // the critical point concerned
  double value = 0, limit = 0;
};
std::string describe(const DriftRefusal& refusal);

struct DriftEstimate {
  DriftRefusal refusal;
  double rotation_rad = 0;                       // Δθ, counter-clockwise
  Vec2 translation_mm = Vec2::Zero();            // Δr_r, plane frame (I.25)
  Vec2 workpiece_translation_mm = Vec2::Zero();  // Δr_θ, workpiece frame (I.24)
  std::vector<Vec2> located_mm;                  // the critical points found, plane frame
  bool ok() const { return refusal.code == DriftRefusal::Code::none; }
  PlanePose corrected(const PlanePose& primary) const {
    return {primary.position_mm + translation_mm, primary.theta_rad + rotation_rad};
  }
};

// The drift measurement for one library part under one wrist camera: its critical points, the plan,
// and its outline as a distance field. estimate() first registers the boundary points coarsely on
// the outline from the primary pose (Gauss–Newton on the distance field, as the contour fitting of
// docs/vision.md), so each piece's points can be told from its neighbours' however close they lie;
// then locates the critical points by their fits and solves (I.14)–(I.25), twice, the second time
// about the drift the first found.
class DriftEstimator {
 public:
  DriftEstimator(const Part& part, const WristCameraConfig& camera, DriftSettings settings = {});
  const std::vector<CriticalPoint>& critical_points() const { return critical_; }
  const std::optional<DriftPlan>& plan() const { return plan_; }
  // The effector pose, turned to the primary θ, that centres the window on M (I.11's P_r).
  PlanePose aiming_effector(const PlanePose& primary) const;
  // The drift from `primary`, from the boundary points (plane frame) of an image taken with the
  // effector at `effector`.
  DriftEstimate estimate(const PlanePose& primary, const PlanePose& effector, std::span<const Vec2> boundary) const;

 private:
  PlanePose register_outline(const PlanePose& start, std::span<const Vec2> boundary) const;

  WristCameraConfig camera_;
  DriftSettings settings_;
  std::vector<CriticalPoint> critical_;
  std::optional<DriftPlan> plan_;
  ContourModel outline_;
};

// (I.13): from the effector pose that aimed the camera at M to the drifted part's centroid, turned by Δθ.
PlanePose compensation(const PlanePose& aiming_effector, const PlanePose& primary, const DriftEstimate& drift);

}  // namespace workcell::vision
