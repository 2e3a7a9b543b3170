#pragma once
// The primary camera (thesis 2.1.1.2): a binary camera whose window on the belt is 265 mm across by
// 46 mm along the belt (128 × 64 pixels), triggered first by the part detector and then by the belt
// encoder every window length of belt travel, so consecutive frames abut on the belt.
//
// Belt frame used throughout the vision module (mm): u along the belt, downstream positive, from the
// camera's optical axis as the belt stood when the first frame was triggered (a belt-fixed frame, so
// a part lying still on the belt keeps its u); v across the belt from the belt centreline, positive
// to the left looking downstream; z up; angles from +u toward +v.
//
// Camera image (a top view as displayed, rows stacked frame after frame): column x grows toward −v,
// row y grows upstream (−u); frame k occupies rows [64k, 64k + 64). In image mm on the belt plane
// (x_mm = column·mm_per_px_across, y_mm = row·mm_per_px_along):
//   u = window_along/2 − y_mm,   v = axis_lateral + window_across/2 − x_mm.
// A point at height h above the belt projects through the pinhole at height H onto the belt plane
// magnified by H / (H − h) about the optical axis of the frame that sees it (parallax).

#include "workcell/vision/parts.hpp"

namespace workcell::vision {

struct CameraConfig {
  int columns = 128;                // across the belt
  int rows = 64;                    // along the belt, per frame
  double window_across_mm = 265.0;  // on the belt plane
  double window_along_mm = 46.0;    // on the belt plane; also the belt travel between frames
  double height_mm = 1000.0;        // pinhole above the belt plane
  double axis_lateral_mm = 0.0;     // optical axis from the belt centreline (+ to the left)
  double exposure_ms = 8.0;
  double transmission_ms = 6.0;  // Idetix DMA (t_it = 14 ms); the MicronEye took 67 ms (t_it = 75 ms)
  int max_frames = 4;            // frames taken per part at most before "incomplete"

  static CameraConfig idetix() { return {}; }
  static CameraConfig micron_eye() {
    CameraConfig c;
    c.transmission_ms = 67.0;
    return c;
  }

  double mm_per_px_across() const { return window_across_mm / columns; }
  double mm_per_px_along() const { return window_along_mm / rows; }
  // Scale of the belt-plane image of a plane at height h: H / (H − h).
  double magnification(double plane_height_mm) const { return height_mm / (height_mm - plane_height_mm); }
  // Image mm (see above) to the belt frame (u, v) of a point at plane_height_mm above the belt (0: on
  // the belt plane, where the mapping is the plain one above), undoing the parallax of the frame
  // whose rows hold it; and back, through the frame whose axis is nearest.
  Vec2 image_to_belt(const Vec2& image_mm, double plane_height_mm = 0) const;
  Vec2 belt_to_image(const Vec2& belt_mm, double plane_height_mm = 0) const;
  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// A direction in the image (from +x toward +y) in the belt frame (from +u toward +v): the image's x is
// −v and its y is −u, so θ = −π/2 − φ, wrapped into [0, period_rad) of the part's symmetry.
double image_to_belt_angle(double image_rad, double period_rad);

// Thesis 2.1.1.2: t_it = exposure + transmission per frame; t_if = l_f / v_c − t_it is what is left
// for processing each frame before the next one arrives.
struct FrameTiming {
  double acquisition_ms;        // t_it
  double processing_window_ms;  // t_if (negative: frames arrive faster than they are acquired)
};
FrameTiming frame_timing(const CameraConfig& camera, double belt_speed_mm_s);

}  // namespace workcell::vision
