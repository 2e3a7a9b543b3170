#pragma once
// The supervisor and path task of one operating cycle (thesis 2.2, 4.3): wait for the detector,
// let vision acquire and analyse, intercept the part with the path model, synchronise with it
// until the downstream limit of the envelope, return home. It runs once per sample period τs,
// reads the belt encoder and the vision reports, and streams increments to the robot's port.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "workcell/control/belt_estimator.hpp"
#include "workcell/control/channel.hpp"
#include "workcell/control/command_streamer.hpp"
#include "workcell/control/feedback_sample.hpp"
#include "workcell/control/observation.hpp"
#include "workcell/control/reason.hpp"
#include "workcell/control/task.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/planning/path_model.hpp"
#include "workcell/planning/point_to_point.hpp"
#include "workcell/plant/ports.hpp"

namespace workcell::control {

// `wait`: the part is known but could only be met upstream of the envelope; the robot holds.
enum class CyclePhase { idle, acquire, analyse, wait, intercept, transition, synchronise, ret, done, refused, aborted };
const char* to_string(CyclePhase phase);

struct Envelope {
  double upstream_limit = -0.62;   // m, cell-frame x
  double downstream_limit = 0.61;  // m
};

// Where the robot waits for the part (appendix J, 3.1–3.3). Each is a policy of the supervisor over
// the same path models.
enum class ControlScheme {
  home_intercept = 1,        // wait at home; intercept once the analysis is done
  wait_after_detection = 2,  // on detection, move to the waiting position; intercept from there
  wait_at_limit = 3,         // wait at the waiting position (the upstream limit) from the start, and return there
};

struct CycleConfig {
  Vec3 home = Vec3::Zero();
  ControlScheme scheme = ControlScheme::home_intercept;
  Vec3 waiting_position = Vec3::Zero();  // schemes 2 and 3
  Envelope envelope;
  planning::MoveLimits return_move;
  // The arm's joint limits: every return, and the move to the waiting position, is fitted to them
  // (planning::fit_to_joint_limits) when it begins. None: they keep return_move (an arm without
  // joints, or without the data).
  std::shared_ptr<const planning::JointLimitCheck> joint_limits;
  BeltEstimatorConfig belt;  // how v_c[k] is measured from the encoder
  // Turn the effector to the part's orientation θ while tracking it (the thesis synchronises "with
  // the robot rotated to the part's orientation", I.5), and back to the home rotation on return, at
  // rotation_speed. Off: the rotation count is always zero.
  bool orient_effector = false;
  double rotation_speed = 90 * units::deg;  // rad/s
  // Where the robot stands, at rest, when the controller starts; none: at its home. A line's robot
  // going straight on from one part to the next starts where the last one left it (docs/line.md).
  std::optional<Vec3> start;
  Vec3 start_position() const { return start.value_or(home); }
  // s: no interception starts before then; the robot holds (a line's robot still busy with its last part).
  double hold_until = -std::numeric_limits<double>::infinity();
  // m/s²: while intercepting, the command's velocity changes no faster than this (the same for
  // every path model), from rest at the departure; the landing increment, which puts the command on
  // the part, is never held back. None: the model's own increments, a step to full speed at the
  // departure as the thesis has it.
  std::optional<double> approach_acceleration;
};

// Published every sample.
struct CycleStatus {
  CyclePhase phase = CyclePhase::idle;
  Vec3 command = Vec3::Zero();    // p_r[k] after this sample's increment (the path task's, unquantised)
  std::optional<Vec3> part;       // p_w[k] when the part is known
  double belt_speed = 0.0;        // v_c[k] as measured
  double command_rotation = 0.0;  // rad, the effector's rotation after this sample's increment
  double belt_innovation = 0.0;   // m, the belt estimator's (kalman; 0 otherwise)
};

// Where the path task's target lies from the part's position p_w (the drift task's aiming pose and
// correction, appendix I.5).
struct TargetOffset {
  Vec3 offset = Vec3::Zero();  // m, cell frame
  double rotation = 0.0;       // rad, added to the part's θ (with CycleConfig::orient_effector)
};

// What happened in the cycle, for the summary.
struct CycleEvents {
  std::optional<double> detect_time, observation_time, track_start_time, return_time, done_time;
  std::optional<double> interception_command_time;  // the sample of the last interception increment
  std::optional<Vec3> interception_command;         // p_r at that sample
  std::optional<Vec3> return_command;               // p_r when the return began
  std::optional<Reason> refusal;                    // refused before moving
  std::optional<Reason> abort_reason;               // given up after moving
  std::optional<Reason> fault;                      // the robot or the command guard complained
  std::int64_t clipped_samples = 0;
  // The limits of the return and of the move to the waiting position, when fitted to the joints.
  std::optional<planning::FittedMove> return_fit, waiting_fit;
};

class CycleTask final : public Task {
 public:
  CycleTask(const CycleConfig& config, std::unique_ptr<planning::PathModel> model,
            const planning::ControllerTiming& timing, plant::RobotPort& robot, const plant::BeltSensor& belt,
            const Channel<VisionReport>& vision);

  std::string_view name() const override { return "cycle"; }
  void step(const Release& release) override;

  const Channel<CycleStatus>& status() const { return status_; }
  Channel<CycleStatus>& status() { return status_; }
  const CycleEvents& events() const { return events_; }
  CyclePhase phase() const { return phase_; }
  const planning::PathModel& model() const { return *model_; }
  const std::optional<Observation>& observation() const { return observation_; }
  // Closes the outer loop: while synchronising, the latest output of the feedback task (a position
  // offset along x) is added to every increment (5.8).
  void attach_feedback(const Channel<FeedbackSample>& feedback) { feedback_.emplace(feedback); }
  // While tracking, the target is p_w plus the latest of these, and the rotation θ plus its rotation
  // (control/drift_task.hpp).
  void attach_target_offset(const Channel<TargetOffset>& offset) { target_offset_.emplace(offset); }

 private:
  Vec3 track(double now, const Vec3& part, double belt_speed);
  // The model's increment, or the nearest one approach_acceleration allows.
  Vec3 approach(const planning::PathStep& step);
  Vec3 rest_position() const;  // where the robot goes back to after the cycle
  // This sample's change of the effector's rotation: toward θ (plus the target offset's) while
  // tracking, toward the home rotation otherwise, no faster than rotation_speed.
  double turn(const std::optional<TargetOffset>& offset) const;
  // Starts the move back to rest at `velocity`, the command's (m/s), so that it does not jump.
  void begin_return(double now, const Vec3& velocity);
  // return_move's limits for a move from `from` at `velocity` to `to`, fitted to the joint limits
  // (recorded in `fit`) when the config has them.
  planning::MoveLimits move_limits(const Vec3& from, const Vec3& velocity, const Vec3& to,
                                   std::optional<planning::FittedMove>& fit) const;
  // Gives up a cycle the robot has started: back to rest from the command's last velocity, which
  // mid-interception is far from the belt's.
  void abort(const Reason& why, double now);

  CycleConfig config_;
  std::unique_ptr<planning::PathModel> model_;
  planning::ControllerTiming timing_;
  plant::RobotPort& robot_;
  const plant::BeltSensor& belt_;
  Reader<VisionReport> vision_;
  CommandStreamer streamer_;
  planning::PointToPoint return_move_;
  planning::PointToPoint waiting_move_;
  Channel<CycleStatus> status_;
  CycleEvents events_;
  CyclePhase phase_ = CyclePhase::idle;
  std::optional<Observation> observation_;
  BeltEstimator belt_speed_;
  std::optional<Reader<FeedbackSample>> feedback_;
  std::optional<Reader<TargetOffset>> target_offset_;
  std::int64_t k_ = 0;                     // this release's index
  std::optional<Vec3> approach_velocity_;  // m/s, the command's while intercepting under approach_acceleration
  Vec3 last_increment_ = Vec3::Zero();     // the increment sent in the last sample
};

}  // namespace workcell::control
