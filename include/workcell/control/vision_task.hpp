#pragma once
// The vision task (thesis 2.1): when the detector fires it takes the first frame, then one every
// l_f of belt travel; each frame reaches the host t_it after it was taken and is analysed when the
// previous one is done. It publishes its progress for the supervisor: detected, acquired (the last
// frame is in), analysed (with the observation) or refused. What the frames show, and how long
// their analysis takes, comes from the camera port.
#include <array>
#include <optional>

#include "workcell/control/channel.hpp"
#include "workcell/control/observation.hpp"
#include "workcell/control/task.hpp"
#include "workcell/plant/ports.hpp"

namespace workcell::control {

struct VisionTaskConfig {
  double frame_length = 0.046;       // m of belt travel per frame (l_f)
  double transfer_overhead = 0.014;  // t_it: exposure + transmission per frame, s
};

class VisionTask final : public Task {
 public:
  VisionTask(const VisionTaskConfig& config, plant::CameraPort& camera);
  std::string_view name() const override { return "vision"; }
  void step(const Release& release) override;
  const Channel<VisionReport>& reports() const { return reports_; }
  int frames() const { return report_.frames_needed; }

 private:
  VisionTaskConfig config_;
  plant::CameraPort& camera_;
  Channel<VisionReport> reports_;
  VisionReport report_;
  std::optional<double> trigger_belt_position_;
  std::optional<plant::FrameAnalysis> analysis_;
  std::optional<Observation> observation_;
  std::array<double, Observation::kMaxFrames> capture_times_{};
  int taken_ = 0;
  std::optional<double> ready_time_;
  bool delivered_ = false;
};

}  // namespace workcell::control
