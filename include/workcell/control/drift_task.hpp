#pragma once
// Incremental image processing in the cycle (appendix I.5): once the robot has synchronised with the
// part (the path task has turned the effector, and the camera with it, to the part's θ), the drift
// task moves the effector onto the aiming pose (its target offset by R(θ)·(r_p − r_w), so the
// wrist camera's window is centred on M), lets it settle, takes one secondary image, measures the
// part's drift since the primary image, and hands the path task the correction: the target offset
// becomes Δr_r, the compensation vector (I.13) being the change, and the effector's rotation
// θ + Δθ (the path task turns it, CycleConfig::orient_effector). The position offset moves at a
// limited speed, so the robot can follow; the path task limits the rotation's speed.
// docs/wrist_camera.md.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workcell/control/channel.hpp"
#include "workcell/control/cycle_task.hpp"
#include "workcell/control/observation.hpp"
#include "workcell/control/task.hpp"
#include "workcell/plant/ports.hpp"
#include "workcell/vision/drift.hpp"

namespace workcell::control {

struct DriftCorrectionConfig {
  vision::WristCameraConfig camera;  // the wrist camera as the controller knows it
  std::shared_ptr<const vision::PartsLibrary> parts;
  std::string part;            // the part measured when the primary analysis names none (ground truth)
  double measure_after = 1.0;  // s after synchronisation starts before aiming
  double settle_time = 0.3;    // s from reaching the aiming pose to the frame
  double offset_speed = 0.1;   // m/s the target offset moves at
  bool apply = true;           // false: measure only (the correction is not fed to the path task)
};

struct DriftEvents {
  std::optional<double> aim_time, frame_time;
  std::optional<vision::DriftEstimate> estimate;  // the measurement, or its refusal
  bool strobe_not_ready = false;                  // the frame was refused by the strobe
  std::optional<double> effector_rotation;        // rad, θ + Δθ once measured
};

class DriftTask final : public Task {
 public:
  // Throws std::invalid_argument when the part is not in the library.
  DriftTask(const DriftCorrectionConfig& config, plant::WristCameraPort& camera, const Channel<CycleStatus>& cycle,
            const Channel<VisionReport>& vision);
  std::string_view name() const override { return "drift"; }
  void step(const Release& release) override;
  const Channel<TargetOffset>& output() const { return output_; }
  const DriftEvents& events() const { return events_; }

 private:
  enum class Stage { waiting, aiming, settling, done };
  const vision::DriftEstimator* estimator_for(const plant::PartName& identity) const;

  DriftCorrectionConfig config_;
  plant::WristCameraPort& camera_;
  Reader<CycleStatus> cycle_;
  Reader<VisionReport> vision_;
  std::vector<vision::DriftEstimator> estimators_;  // one per library part
  std::vector<std::string> names_;
  std::optional<Observation> observation_;
  std::optional<double> synchronising_since_, settled_since_, last_step_;
  Stage stage_ = Stage::waiting;
  Vec3 offset_ = Vec3::Zero(), goal_ = Vec3::Zero();  // m, added to the part's position p_w
  double rotation_ = 0.0;                             // rad, added to the part's θ: Δθ once measured
  DriftEvents events_;
  Channel<TargetOffset> output_;
};

}  // namespace workcell::control
