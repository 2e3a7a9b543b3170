#include "workcell/remote/cell_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace workcell::remote {

void CellLink::update(const link::SensorState& state) {
  // The detector's event is repeated in every state, numbered: a new number is a new event.
  detection_.reset();
  if (state.detections > detections_seen_) {
    detections_seen_ = state.detections;
    detection_ = DetectorEvent{seconds(state.detection_time_ns), state.detection_belt_position};
  }
  sensor_ = state;
}

double CellLink::seconds(std::uint64_t time_ns) const {
  return static_cast<double>(static_cast<std::int64_t>(time_ns - epoch_ns_)) * 1e-9;
}

namespace {

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

plant::AlterReply CellLink::alter(const plant::AlterCounts& counts) {
  const auto& c = counts.position;
  const double increment =
      norm({static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])}) * config_.quantum;
  const double rotation = std::abs(static_cast<double>(counts.rotation)) * config_.rotation_quantum;
  // The robot would refuse it: refuse it here, before it leaves.
  if (increment > config_.max_increment * (1 + 1e-12))
    return {plant::AlterReply::Refusal::over_speed_limit, increment, config_.max_increment};
  if (rotation > config_.max_rotation_increment * (1 + 1e-12))
    return {plant::AlterReply::Refusal::over_rotation_limit, rotation, config_.max_rotation_increment};
  pending_ = counts;
  return {};
}

void CellLink::update(const link::RobotState& state) {
  using link::CommandResult;
  if (robot_ &&
      (state.command_result == CommandResult::missed || state.command_result == CommandResult::over_speed_limit)) {
    for (std::size_t i = 0; i < 3; ++i) carry_[i] += last_sent_.position[i];
    carry_rotation_ += last_sent_.rotation;
    if (last_sent_ != plant::AlterCounts{}) ++resent_;
  }
  robot_ = state;
  if (state.fault && !first_fault_) first_fault_ = state;
}

std::string CellLink::fault_detail() const {
  if (!first_fault_) return "";
  return fmt::format("the robot reported a fault in period {}: {}", first_fault_->cycle,
                     link::describe(first_fault_->fault_code));
}

plant::AlterCounts CellLink::take_command() {
  std::array<double, 3> total{};
  for (std::size_t i = 0; i < 3; ++i) total[i] = static_cast<double>(carry_[i] + pending_.position[i]);
  const double length = norm(total);
  const double limit = std::floor(config_.max_increment / config_.quantum);
  // Keep the direction; truncate toward zero so the command stays within the robot's limit.
  const double scale = length > limit ? limit / length : 1.0;
  plant::AlterCounts out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out.position[i] = static_cast<std::int32_t>(std::trunc(total[i] * scale));
    carry_[i] = static_cast<std::int64_t>(total[i]) - out.position[i];
  }
  // The rotation has its own limit; what is over it goes with the next commands.
  const std::int64_t turn = carry_rotation_ + pending_.rotation;
  const auto turn_limit =
      static_cast<std::int64_t>(std::floor(config_.max_rotation_increment / config_.rotation_quantum));
  out.rotation = static_cast<std::int32_t>(std::clamp(turn, -turn_limit, turn_limit));
  carry_rotation_ = turn - out.rotation;
  pending_ = {};
  last_sent_ = out;
  return out;
}

std::array<std::uint16_t, 6> CellLink::registers() const {
  return robot_ ? robot_->joint_registers : std::array<std::uint16_t, 6>{};
}

plant::FrameAnalysis CellLink::take_first_frame() {
  // The cell's camera station analyses the part's frames and sends the result before the sensor
  // state with the detection; without it the part is refused.
  if (!analysis_ || analysis_->detection != detections_seen_) {
    refusal_detail_ = "no analysis of the part arrived from the camera station";
    plant::FrameAnalysis none;
    none.processing.assign(1, 0.0);
    return none;
  }
  refusal_detail_ = std::string(analysis_->refusal_detail.view());
  return link::frame_analysis(*analysis_);
}

std::optional<sim::PlantTruth> CellLink::truth() const {
  if (!truth_) return std::nullopt;
  const auto& t = *truth_;
  return sim::PlantTruth{t.belt_position,
                         t.belt_speed,
                         Vec3(t.part_target[0], t.part_target[1], t.part_target[2]),
                         Vec3(t.effector[0], t.effector[1], t.effector[2]),
                         t.part_theta,
                         t.effector_rotation};
}

}  // namespace workcell::remote
