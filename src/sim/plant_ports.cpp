#include "workcell/sim/plant_ports.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace workcell::sim {

SimulatedEncoderBoard::SimulatedEncoderBoard(const plant::Arm& arm, double delay) : arm_(arm), delay_(delay) {
  if (!arm.counters()) throw std::invalid_argument("the arm's controller model has no joint encoders");
}

void SimulatedEncoderBoard::sample(double t) {
  if (delay_ <= 0.0) return;
  history_.push_back({t, arm_.counters()->registers()});
  // Keep the newest reading at least `delay` old, and everything after it.
  while (history_.size() > 1 && history_[1].time <= t - delay_ + 1e-12) history_.pop_front();
}

std::array<std::uint16_t, 6> SimulatedEncoderBoard::registers() const {
  if (delay_ <= 0.0 || history_.empty()) return arm_.counters()->registers();
  return history_.front().registers;
}

std::array<double, 6> SimulatedEncoderBoard::preset_angles() const {
  std::array<double, 6> out{};
  for (int j = 0; j < 6; ++j) out[static_cast<std::size_t>(j)] = arm_.counter_start()[j];
  return out;
}

SimulatedCamera::SimulatedCamera(const Scenario& s, const CameraView& view)
    : view_(view), source_(s.plant.vision_source), noise_config_(s.plant.vision) {
  const auto& p = s.plant;
  if (source_ == VisionSource::ground_truth) {
    noise_ = std::make_unique<cell::Normal>(p.vision.seed);
    ground_truth_frames_ = std::max(1, static_cast<int>(std::ceil(p.workpiece.length / p.camera.frame_length - 1e-9)));
  } else {
    station_ = std::make_unique<vision::CameraStation>(*p.station, *p.parts);
    part_ = p.workpiece.part;
    station_x_ = p.camera.station_x;
    centreline_ = p.conveyor.centreline_y;
    target_z_ = p.conveyor.surface_z + p.workpiece.height;
  }
}

plant::FrameAnalysis SimulatedCamera::take_first_frame() {
  return source_ == VisionSource::ground_truth ? ground_truth() : camera();
}

plant::FrameAnalysis SimulatedCamera::ground_truth() const {
  const auto& v = noise_config_;
  auto& noise = *noise_;
  plant::FrameAnalysis a;
  a.found = true;
  a.position = view_.part_target + Vec3(v.position_noise * noise(), v.position_noise * noise(), 0.0);
  a.theta = view_.part_theta + v.orientation_noise * noise();
  a.belt_counts = view_.belt_counts;
  a.identity = plant::PartName::of("ground-truth");
  a.frames = ground_truth_frames_;
  a.processing.assign(static_cast<std::size_t>(a.frames), v.processing_per_frame);
  a.matching = v.matching_time;
  return a;
}

plant::FrameAnalysis SimulatedCamera::camera() {
  // The belt frame of the vision module: along the belt from the optical axis, across from the
  // centreline (+y, to the left looking downstream), θ from downstream toward the left.
  const vision::BeltPose pose{(view_.part_target.x() - station_x_) * 1e3, (view_.part_target.y() - centreline_) * 1e3,
                              view_.part_theta};
  const auto r = station_->observe(part_, pose, std::max(view_.belt_speed, 1e-6) * 1e3, noise_config_.seed);
  plant::FrameAnalysis a;
  a.frames = r.frames;
  const auto& timing = station_->config().timing;
  double frames_ms = 0;
  for (double area : r.area_fraction) {
    a.processing.push_back((timing.per_area_ms * area + timing.per_frame_ms) * 1e-3);
    frames_ms += timing.per_area_ms * area + timing.per_frame_ms;
  }
  a.matching = std::max(0.0, r.modelled_processing_ms - frames_ms) * 1e-3;
  a.belt_counts = view_.belt_counts;
  if (const auto* best = r.best()) {
    a.found = true;
    a.position = Vec3(station_x_ + best->along_mm * 1e-3, centreline_ + best->lateral_mm * 1e-3, target_z_);
    a.theta = best->theta_rad;
    a.symmetry = best->symmetry_rad;
    a.identity = plant::PartName::of(best->identity);
    a.confidence = best->confidence;
  } else if (r.refusals.empty()) {
    a.refusal = vision::RefusalReason::no_part;
    refusal_detail_ = "no part in the image";
  } else {
    a.refusal = r.refusals.front().reason;
    refusal_detail_ = std::string(to_string(r.refusals.front().reason)) + ": " + r.refusals.front().detail;
  }
  return a;
}

SimulatedWristCamera::SimulatedWristCamera(const vision::WristCameraConfig& config, const vision::Part& part,
                                           const CameraView& view, const plant::Arm& arm, std::uint64_t seed)
    : camera_(config), part_(part), view_(view), arm_(arm), seed_(seed) {}

plant::WristFrame SimulatedWristCamera::take_frame() {
  plant::WristFrame frame;
  if (last_flash_ && view_.time - *last_flash_ < camera_.config().recharge_s) return frame;
  last_flash_ = view_.time;
  const Vec3 tool = arm_.tool_position();
  frame.taken = true;
  frame.effector = {{tool.x() * 1e3, tool.y() * 1e3}, arm_.tool_rotation()};
  const vision::PlanePose part{{view_.part_target.x() * 1e3, view_.part_target.y() * 1e3}, view_.part_theta};
  camera_.take(part_, part, frame.effector, seed_++);
  frame.boundary = camera_.boundary_points(frame.effector);
  return frame;
}

}  // namespace workcell::sim
