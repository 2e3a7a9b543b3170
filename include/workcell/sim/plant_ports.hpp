#pragma once
// The controller's ports over the simulated plant's models: the ALTER port into the motion
// controller, the belt encoder, the joint counters (with the measurement's delay) and the camera
// station (detector, frame trigger, and what the frames show: ground truth with noise, or frames
// rendered from the parts library and analysed by the vision module).
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "workcell/cell/conveyor.hpp"
#include "workcell/cell/random.hpp"
#include "workcell/cell/workpiece.hpp"
#include "workcell/plant/arm.hpp"
#include "workcell/plant/motion_controller.hpp"
#include "workcell/plant/ports.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/vision/station.hpp"
#include "workcell/vision/wrist_camera.hpp"

namespace workcell::sim {

class SimulatedRobotPort final : public plant::RobotPort {
 public:
  SimulatedRobotPort(plant::MotionController& mc, const plant::Arm& arm) : mc_(mc), arm_(arm) {}
  double quantum() const override { return mc_.config().quantum; }
  double sample_period() const override { return mc_.config().sample_period; }
  double max_increment() const override { return mc_.max_increment(); }
  double rotation_quantum() const override { return mc_.config().rotation_quantum; }
  double max_rotation_increment() const override { return mc_.max_rotation_increment(); }
  plant::AlterReply alter(const plant::AlterCounts& counts) override { return mc_.alter(counts); }
  bool faulted() const override { return arm_.fault().has_value(); }

 private:
  plant::MotionController& mc_;
  const plant::Arm& arm_;
};

class SimulatedBeltSensor final : public plant::BeltSensor {
 public:
  SimulatedBeltSensor(const cell::Conveyor& conveyor, const cell::BeltEncoder& encoder)
      : conveyor_(conveyor), encoder_(encoder) {}
  std::int64_t counts() const override { return encoder_.counts(conveyor_.position()); }
  double resolution() const override { return encoder_.resolution(); }

 private:
  const cell::Conveyor& conveyor_;
  const cell::BeltEncoder& encoder_;
};

// The PUMA's counter board, whose readings reach the controller `delay` seconds late (the link's
// transfer and the computation of the thesis's transputer).
class SimulatedEncoderBoard final : public plant::JointEncoderBoard {
 public:
  SimulatedEncoderBoard(const plant::Arm& arm, double delay);
  std::array<std::uint16_t, 6> registers() const override;
  std::array<double, 6> preset_angles() const override;
  // Records the counters at time t (every fine step).
  void sample(double t);

 private:
  const plant::Arm& arm_;
  double delay_;
  struct Reading {
    double time;
    std::array<std::uint16_t, 6> registers;
  };
  std::deque<Reading> history_;  // newest last; only with a delay
};

// The camera station's truth at each fine step, as the simulator sets it.
struct CameraView {
  std::optional<plant::CameraPort::DetectorEvent> detection;  // this step's detector event
  double belt_position = 0.0;                                 // true belt travel, m
  double belt_speed = 0.0;                                    // true belt speed, m/s
  std::int64_t belt_counts = 0;
  Vec3 part_target = Vec3::Zero();  // true target point of the part now
  double part_theta = 0.0;          // rad, its true orientation
  double time = 0.0;                // s
};

class SimulatedCamera final : public plant::CameraPort {
 public:
  SimulatedCamera(const Scenario& scenario, const CameraView& view);
  std::optional<DetectorEvent> detection() const override { return view_.detection; }
  double belt_position() const override { return view_.belt_position; }
  plant::FrameAnalysis take_first_frame() override;
  std::string refusal_detail() const override { return refusal_detail_; }

 private:
  plant::FrameAnalysis ground_truth() const;
  plant::FrameAnalysis camera();

  const CameraView& view_;
  VisionSource source_;
  GroundTruthVisionConfig noise_config_;
  std::unique_ptr<cell::Normal> noise_;
  int ground_truth_frames_ = 1;
  std::unique_ptr<vision::CameraStation> station_;
  std::string part_;
  double station_x_ = 0.0, centreline_ = 0.0, target_z_ = 0.0;
  std::string refusal_detail_;
};

// The wrist camera over the simulated part: the frame is rendered where the arm's tool really is and
// turned as it really is, with the strobe's recharge time between flashes.
class SimulatedWristCamera final : public plant::WristCameraPort {
 public:
  SimulatedWristCamera(const vision::WristCameraConfig& config, const vision::Part& part, const CameraView& view,
                       const plant::Arm& arm, std::uint64_t seed);
  plant::WristFrame take_frame() override;

 private:
  vision::WristCamera camera_;
  const vision::Part& part_;
  const CameraView& view_;
  const plant::Arm& arm_;
  std::uint64_t seed_;
  std::optional<double> last_flash_;
};

}  // namespace workcell::sim
