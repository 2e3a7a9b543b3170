#pragma once
// The auxiliary wrist camera of appendix I.3 and appendix K: a MicronEye-like binary camera, one
// OpticRAM array of 128 × 256 pixels, looking down from the wrist with its optical axis a fixed
// offset r_w from the joint-6 axis and turning with the effector; a strobe light lights each frame.
//
// Plane frame: the cell's (or the belt's) x, y in mm with angles counter-clockwise from +x. The
// window's columns run along the camera's own x axis, which is the effector's x axis turned by
// mount_angle_rad; its rows run along the camera's −y (the image is a top view as displayed, as the
// primary camera's: docs/vision.md). The field of view is what the window covers on the part's top
// face (the working distance is fixed by the synchronisation height, so no parallax).

#include <cstdint>
#include <vector>

#include "workcell/vision/blobs.hpp"
#include "workcell/vision/image.hpp"
#include "workcell/vision/parts.hpp"
#include "workcell/vision/render.hpp"

namespace workcell::vision {

// A position and an angle in the plane frame.
struct PlanePose {
  Vec2 position_mm = Vec2::Zero();
  double theta_rad = 0.0;
};

struct WristCameraConfig {
  int columns = 256;               // along the camera's x axis
  int rows = 128;                  // along its y axis
  double field_x_mm = 128.0;       // the window on the part's top face, along the columns
  double field_y_mm = 64.0;        // and along the rows
  Vec2 offset_mm = Vec2(0, 60.0);  // r_w: joint-6 axis to the optical axis, effector frame (errata 15)
  double mount_angle_rad = 0.0;    // the camera's x axis from the effector's
  double recharge_s = 8.0;         // the strobe's charging time: frames at least this far apart (appendix K)
  RenderConfig render;
  // Throws std::invalid_argument naming the first bad field.
  void validate() const;

  Vec2 mm_per_px() const { return {field_x_mm / columns, field_y_mm / rows}; }
  // Where the window is, and which way its columns run, for an effector at `effector`.
  PlanePose window(const PlanePose& effector) const;
  // The effector pose that centres the window on `point` with the effector turned to theta.
  PlanePose effector_aiming_at(const Vec2& point, double theta_rad) const;
  // Plane ↔ image pixels (x along the columns, y down the rows) for a window at `window`.
  Vec2 to_image(const PlanePose& window, const Vec2& plane_mm) const;
  Vec2 to_plane(const PlanePose& window, const Vec2& image_px) const;
  // Whether a plane point lies inside the window by at least margin_mm.
  bool inside(const PlanePose& window, const Vec2& plane_mm, double margin_mm) const;
};

class WristCamera {
 public:
  explicit WristCamera(WristCameraConfig config);
  const WristCameraConfig& config() const { return config_; }

  // The secondary image of a part lying at `part` (plane frame) with the effector at `effector`.
  const BinaryImage& take(const Part& part, const PlanePose& part_pose, const PlanePose& effector, std::uint64_t seed);
  // The boundary points of the silhouettes in the last image (where the outline crosses a row or a
  // column of pixels), in the plane frame; specks below min_blob_px pixels are left out.
  const std::vector<Vec2>& boundary_points(const PlanePose& effector, int min_blob_px = 20);

 private:
  WristCameraConfig config_;
  Renderer renderer_;
  Labeller labeller_;
  BinaryImage image_;
  Components components_;
  std::vector<Vec2> boundary_;
};

}  // namespace workcell::vision
