#include "workcell/remote/cell_link.hpp"

#include <fmt/format.h>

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

plant::AlterReply CellLink::alter(const plant::AlterCounts& counts) {
  const double increment =
      std::sqrt(static_cast<double>(counts[0]) * counts[0] + static_cast<double>(counts[1]) * counts[1] +
                static_cast<double>(counts[2]) * counts[2]) *
      config_.quantum;
  // The robot would refuse it: refuse it here, before it leaves.
  if (increment > config_.max_increment * (1 + 1e-12))
    return {plant::AlterReply::Refusal::over_speed_limit, increment, config_.max_increment};
  pending_ = counts;
  return {};
}

void CellLink::update(const link::RobotState& state) {
  using link::CommandResult;
  if (robot_ &&
      (state.command_result == CommandResult::missed || state.command_result == CommandResult::over_speed_limit)) {
    for (std::size_t i = 0; i < 3; ++i) carry_[i] += last_sent_[i];
    if (last_sent_ != plant::AlterCounts{0, 0, 0}) ++resent_;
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
  for (std::size_t i = 0; i < 3; ++i) total[i] = static_cast<double>(carry_[i] + pending_[i]);
  const double norm = std::sqrt(total[0] * total[0] + total[1] * total[1] + total[2] * total[2]);
  const double limit = std::floor(config_.max_increment / config_.quantum);
  // Keep the direction; truncate toward zero so the command stays within the robot's limit.
  const double scale = norm > limit ? limit / norm : 1.0;
  plant::AlterCounts out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = static_cast<std::int32_t>(std::trunc(total[i] * scale));
    carry_[i] = static_cast<std::int64_t>(total[i]) - out[i];
  }
  pending_ = {0, 0, 0};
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
  return sim::PlantTruth{t.belt_position, t.belt_speed, Vec3(t.part_target[0], t.part_target[1], t.part_target[2]),
                         Vec3(t.effector[0], t.effector[1], t.effector[2])};
}

}  // namespace workcell::remote
