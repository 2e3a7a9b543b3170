#pragma once
// The controller's ports over the robot and sensor links (docs/protocol.md): what the cell sent
// last, as RobotPort, BeltSensor, JointEncoderBoard and CameraPort. The controller's thread both
// receives (update()) and steps the tasks, so the ports need no locks; alter() keeps the counts for
// the command that answers the current robot state.
#include <cstdint>
#include <optional>
#include <string>

#include "workcell/control/controller.hpp"
#include "workcell/link/messages.hpp"
#include "workcell/plant/ports.hpp"
#include "workcell/sim/plant.hpp"

namespace workcell::remote {

class CellLink final : public plant::RobotPort,
                       public plant::BeltSensor,
                       public plant::JointEncoderBoard,
                       public plant::CameraPort {
 public:
  explicit CellLink(const link::RobotConfig& config) : config_(config) {}

  // What arrived; the part's analysis is kept for take_first_frame().
  // A state saying the last command was missed or refused: its counts go again with the next.
  void update(const link::RobotState& state);
  void update(const link::SensorState& state);
  void update(const link::PartAnalysis& analysis) { analysis_ = analysis; }
  void update(const link::CellTruth& truth) { truth_ = truth; }
  // The counts for the command now: what alter() set since the last call (none: hold) and what the
  // robot missed, within its limit per period (the rest goes with the next commands).
  plant::AlterCounts take_command();
  std::uint64_t resent_commands() const { return resent_; }
  // The first fault the robot reported, said with its period ("" before any).
  std::string fault_detail() const;

  control::ControllerPorts ports() { return {*this, *this, *this, this}; }
  const std::optional<link::RobotState>& robot_state() const { return robot_; }
  // The emulator's truth, for the record (a real cell sends none).
  std::optional<sim::PlantTruth> truth() const;
  // s on the cell's clock: its time stamps less its start (the first robot state's).
  double seconds(std::uint64_t time_ns) const;

  // RobotPort
  double quantum() const override { return config_.quantum; }
  double sample_period() const override { return config_.sample_period; }
  double max_increment() const override { return config_.max_increment; }
  double rotation_quantum() const override { return config_.rotation_quantum; }
  double max_rotation_increment() const override { return config_.max_rotation_increment; }
  plant::AlterReply alter(const plant::AlterCounts& counts) override;
  bool faulted() const override { return robot_ && robot_->fault; }
  // BeltSensor
  std::int64_t counts() const override { return sensor_ ? sensor_->belt_counts : 0; }
  double resolution() const override { return sensor_ ? sensor_->resolution : 1e-4; }
  // JointEncoderBoard
  std::array<std::uint16_t, 6> registers() const override;
  std::array<double, 6> preset_angles() const override { return config_.preset_angles; }
  // CameraPort
  std::optional<DetectorEvent> detection() const override { return detection_; }
  double belt_position() const override { return static_cast<double>(counts()) * resolution(); }
  plant::FrameAnalysis take_first_frame() override;
  std::string refusal_detail() const override { return refusal_detail_; }

  void set_epoch(std::uint64_t time_ns) { epoch_ns_ = time_ns; }

 private:
  link::RobotConfig config_;
  std::optional<link::RobotState> robot_;
  std::optional<link::RobotState> first_fault_;
  std::optional<link::SensorState> sensor_;
  std::optional<link::PartAnalysis> analysis_;
  std::optional<link::CellTruth> truth_;
  std::uint32_t detections_seen_ = 0;
  std::optional<DetectorEvent> detection_;  // on the step of a new detector event
  plant::AlterCounts pending_;
  std::array<std::int64_t, 3> carry_{0, 0, 0};  // counts the robot has not applied yet
  std::int64_t carry_rotation_ = 0;
  plant::AlterCounts last_sent_;
  std::uint64_t resent_ = 0;
  std::string refusal_detail_;
  std::uint64_t epoch_ns_ = 0;
};

}  // namespace workcell::remote
