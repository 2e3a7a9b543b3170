#include "workcell/vision/wrist_camera.hpp"

#include <fmt/core.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace workcell::vision {

namespace {

Eigen::Matrix2d rotation(double angle) { return Eigen::Rotation2Dd(angle).toRotationMatrix(); }

}  // namespace

void WristCameraConfig::validate() const {
  auto fail = [](const char* field, const char* why) {
    throw std::invalid_argument(fmt::format("wrist camera {}: {}", field, why));
  };
  if (columns < 8 || columns > 4096) fail("columns", "must be in [8, 4096]");
  if (rows < 8 || rows > 4096) fail("rows", "must be in [8, 4096]");
  if (!(field_x_mm >= 1 && field_x_mm <= 1000)) fail("field_x_mm", "must be in [1, 1000]");
  if (!(field_y_mm >= 1 && field_y_mm <= 1000)) fail("field_y_mm", "must be in [1, 1000]");
  if (!offset_mm.allFinite() || offset_mm.norm() > 1000) fail("offset_mm", "must be finite and within 1000 mm");
  if (!std::isfinite(mount_angle_rad)) fail("mount_angle", "must be finite");
  if (!(recharge_s >= 0 && recharge_s <= 600)) fail("recharge_s", "must be in [0, 600]");
  render.validate();
}

PlanePose WristCameraConfig::window(const PlanePose& effector) const {
  return {effector.position_mm + rotation(effector.theta_rad) * offset_mm, effector.theta_rad + mount_angle_rad};
}

PlanePose WristCameraConfig::effector_aiming_at(const Vec2& point, double theta_rad) const {
  return {point - rotation(theta_rad) * offset_mm, theta_rad};
}

Vec2 WristCameraConfig::to_image(const PlanePose& window, const Vec2& plane_mm) const {
  const Vec2 q = rotation(-window.theta_rad) * (plane_mm - window.position_mm);
  const Vec2 px = mm_per_px();
  return {columns / 2.0 + q.x() / px.x(), rows / 2.0 - q.y() / px.y()};
}

Vec2 WristCameraConfig::to_plane(const PlanePose& window, const Vec2& image_px) const {
  const Vec2 px = mm_per_px();
  const Vec2 q((image_px.x() - columns / 2.0) * px.x(), (rows / 2.0 - image_px.y()) * px.y());
  return window.position_mm + rotation(window.theta_rad) * q;
}

bool WristCameraConfig::inside(const PlanePose& window, const Vec2& plane_mm, double margin_mm) const {
  const Vec2 q = rotation(-window.theta_rad) * (plane_mm - window.position_mm);
  return std::abs(q.x()) <= field_x_mm / 2 - margin_mm && std::abs(q.y()) <= field_y_mm / 2 - margin_mm;
}

WristCamera::WristCamera(WristCameraConfig config)
    : config_((config.validate(), config)),
      renderer_(config.render),
      labeller_({.width = config.columns, .frame_rows = config.rows, .eight_connected = true, .collect_edges = true}),
      image_(config.columns, config.rows) {}

const BinaryImage& WristCamera::take(const Part& part, const PlanePose& part_pose, const PlanePose& effector,
                                     std::uint64_t seed) {
  // pixel = S·R(−φ)·(x + R(θ)·p − c) + centre, S = diag(1/px, −1/py): the rows run along −y.
  const PlanePose window = config_.window(effector);
  const Vec2 px = config_.mm_per_px();
  const Eigen::Matrix2d s = Vec2(1.0 / px.x(), -1.0 / px.y()).asDiagonal();
  Placement placement;
  placement.linear = s * rotation(part_pose.theta_rad - window.theta_rad);
  placement.offset = config_.to_image(window, part_pose.position_mm);
  renderer_.render(part, placement, seed, image_);
  return image_;
}

const std::vector<Vec2>& WristCamera::boundary_points(const PlanePose& effector, int min_blob_px) {
  const PlanePose window = config_.window(effector);
  labeller_.reset();
  labeller_.add(image_);
  labeller_.finish(components_);
  boundary_.clear();
  for (const Blob& blob : components_.blobs) {
    if (blob.sums.n < min_blob_px) continue;
    for (std::uint32_t i = blob.edge_begin; i < blob.edge_end; ++i) {
      const EdgeSample& e = components_.edges[i];
      boundary_.push_back(config_.to_plane(window, Vec2(e.x2 / 2.0, e.y2 / 2.0)));
    }
  }
  return boundary_;
}

}  // namespace workcell::vision
