#include "workcell/vision/camera.hpp"

#include "workcell/vision/blobs.hpp"
#include "workcell/vision/orientation.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace workcell::vision {

double image_to_belt_angle(double image_rad, double period_rad) {
  return wrap_angle(-std::numbers::pi / 2 - image_rad, period_rad);
}

Vec2 CameraConfig::image_to_belt(const Vec2& image_mm, double plane_height_mm) const {
  const double q = 1.0 / magnification(plane_height_mm);
  const double frame = std::max(0.0, std::floor(image_mm.y() / window_along_mm));
  // Relative to that frame's optical axis, which lay `frame` window lengths upstream.
  const double along = window_along_mm / 2.0 - (image_mm.y() - frame * window_along_mm);
  const double across = window_across_mm / 2.0 - image_mm.x();
  return {q * along - frame * window_along_mm, axis_lateral_mm + q * across};
}

Vec2 CameraConfig::belt_to_image(const Vec2& belt_mm, double plane_height_mm) const {
  const double k = magnification(plane_height_mm);
  const double frame = std::max(0.0, std::round(-belt_mm.x() / window_along_mm));
  const double along = k * (belt_mm.x() + frame * window_along_mm);
  return {window_across_mm / 2.0 - k * (belt_mm.y() - axis_lateral_mm),
          window_along_mm / 2.0 - along + frame * window_along_mm};
}

void CameraConfig::validate() const {
  auto fail = [](const char* field, const std::string& why) {
    throw std::invalid_argument(fmt::format("camera {}: {}", field, why));
  };
  if (columns < 1 || columns > 1024) fail("columns", "must be in [1, 1024]");
  if (rows < 1 || rows > 1024) fail("rows", "must be in [1, 1024]");
  if (!(window_across_mm > 0)) fail("window_across_mm", "must be positive");
  if (!(window_along_mm > 0)) fail("window_along_mm", "must be positive");
  if (!(height_mm > 0)) fail("height_mm", "must be positive");
  if (!std::isfinite(axis_lateral_mm)) fail("axis_lateral_mm", "must be finite");
  if (!(exposure_ms >= 0)) fail("exposure_ms", "must not be negative");
  if (!(transmission_ms >= 0)) fail("transmission_ms", "must not be negative");
  if (max_frames < 1 || max_frames > kMaxFrames) fail("max_frames", fmt::format("must be in [1, {}]", kMaxFrames));
}

FrameTiming frame_timing(const CameraConfig& camera, double belt_speed_mm_s) {
  const double t_it = camera.exposure_ms + camera.transmission_ms;
  return {t_it, camera.window_along_mm / belt_speed_mm_s * 1000.0 - t_it};
}

}  // namespace workcell::vision
