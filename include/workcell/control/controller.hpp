#pragma once
// The cell controller as a component of its own (chapter 3): built from its configuration and the
// ports it talks to, it owns its tasks (vision, cycle = supervisor + path, feedback) and their
// channels, and hands them to whatever executes them: the simulator's stepped executive or the
// real-time runtime. Nothing here knows whether the plant behind the ports is simulated.
#include <optional>
#include <span>
#include <vector>

#include "workcell/config/reader.hpp"
#include "workcell/control/cycle_task.hpp"
#include "workcell/control/drift_task.hpp"
#include "workcell/control/feedback_task.hpp"
#include "workcell/control/task.hpp"
#include "workcell/control/vision_task.hpp"
#include "workcell/planning/registry.hpp"
#include "workcell/robot/model.hpp"

namespace workcell::control {

struct PathConfig {
  enum class Delays { compensated, ignored };
  const planning::PathModelType* model = &planning::path_model_types().front();
  planning::PathSettings settings;
  Delays delays = Delays::compensated;  // ignored: the model assumes no delays (fig. 4.18)
};

// What the controller believes and decides; the plant's truth is configured apart (sim/).
struct ControllerConfig {
  CycleConfig cycle;
  PathConfig path;
  planning::ControllerTiming timing;  // the robot motion controller's delays, as the controller knows them
  VisionTaskConfig vision;
  // The outer loop of chapter 5, with the counter board's description (encoders, coupling: the
  // controller's nominal robot model) and the model its forward kinematics use.
  std::optional<FeedbackConfig> feedback;
  std::optional<robot::RobotModel> counter_model;
  std::optional<robot::RobotModel> feedback_model;
  // The wrist camera's drift measurement and correction (appendix I.5).
  std::optional<DriftCorrectionConfig> drift;

  // The timing the path model uses: the controller's, or zeros for the "delays ignored" controller.
  planning::ControllerTiming model_timing() const;
  // Every problem, keyed by the scenario key it comes from (docs/scenario.md); empty when valid.
  std::vector<config::Issue> validate() const;
};

struct ControllerPorts {
  plant::RobotPort& robot;
  const plant::BeltSensor& belt;
  plant::CameraPort& camera;
  const plant::JointEncoderBoard* encoders = nullptr;  // needed by the feedback loop
  plant::WristCameraPort* wrist_camera = nullptr;      // needed by the drift correction
};

// Where a task runs. Elsewhere (another thread or process, placement/): this controller does not
// build it; the tasks here read its results from an input channel (vision_input(),
// feedback_input()), whose transport the caller wires (dds/), and the caller feeds it what it reads
// (the camera samples; the cycle's status and the counters).
enum class Site { here, elsewhere };
struct TaskSites {
  Site vision = Site::here;
  Site feedback = Site::here;
};

// The feedback task of a controller configuration, for whatever runs it: the Controller, or a
// process of its own (remote/feedback_host). Throws std::invalid_argument without the loop.
FeedbackTask make_feedback_task(const ControllerConfig& config, const plant::JointEncoderBoard& board,
                                const Channel<CycleStatus>& cycle);

class Controller {
 public:
  // Throws config::Error with validate()'s issues, and std::invalid_argument when the feedback
  // loop runs here and has no encoder board.
  Controller(const ControllerConfig& config, ControllerPorts ports, TaskSites sites = {});
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // The tasks that run here, in data-flow order, with their periods.
  std::span<const TaskSlot> tasks() const { return slots_; }
  const ControllerConfig& config() const { return config_; }
  // Null when the task runs elsewhere (or, for feedback, when there is no loop).
  const VisionTask* vision() const { return vision_ ? &*vision_ : nullptr; }
  const CycleTask& cycle() const { return cycle_; }
  const FeedbackTask* feedback() const { return feedback_ ? &*feedback_ : nullptr; }
  // The vision reports the cycle task reads: the task's own here, vision_input() elsewhere.
  const Channel<VisionReport>& vision_reports() const { return vision_ ? vision_->reports() : *vision_site_; }
  // The channel the cycle task reads the reports of a vision task elsewhere from; null unless the
  // vision site is elsewhere.
  Channel<VisionReport>* vision_input() { return vision_site_ ? &*vision_site_ : nullptr; }
  const DriftTask* drift() const { return drift_ ? &*drift_ : nullptr; }
  // The feedback results the path task uses: the task's output here, feedback_input() elsewhere;
  // null without the loop.
  const Channel<FeedbackSample>* feedback_results() const;
  // The channel the path task reads the results of a feedback task elsewhere from; null unless
  // the feedback site is elsewhere.
  Channel<FeedbackSample>* feedback_input() { return feedback_site_ ? &*feedback_site_ : nullptr; }
  // The cycle's status, for a transport that also publishes it (before the first release).
  Channel<CycleStatus>& status_channel() { return cycle_.status(); }

 private:
  ControllerConfig config_;
  std::optional<VisionTask> vision_;
  std::optional<Channel<VisionReport>> vision_site_;  // Site::elsewhere
  CycleTask cycle_;
  std::optional<DriftTask> drift_;
  std::optional<FeedbackTask> feedback_;
  std::optional<Channel<FeedbackSample>> feedback_site_;  // Site::elsewhere
  std::vector<TaskSlot> slots_;
};

}  // namespace workcell::control
