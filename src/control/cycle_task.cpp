#include "workcell/control/cycle_task.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace workcell::control {

const char* to_string(CyclePhase phase) {
  switch (phase) {
    case CyclePhase::idle: return "idle";
    case CyclePhase::acquire: return "acquire";
    case CyclePhase::analyse: return "analyse";
    case CyclePhase::wait: return "wait";
    case CyclePhase::intercept: return "intercept";
    case CyclePhase::transition: return "transition";
    case CyclePhase::synchronise: return "synchronise";
    case CyclePhase::ret: return "return";
    case CyclePhase::done: return "done";
    case CyclePhase::refused: return "refused";
    case CyclePhase::aborted: return "aborted";
  }
  return "?";
}

CycleTask::CycleTask(const CycleConfig& config, std::unique_ptr<planning::PathModel> model,
                     const planning::ControllerTiming& timing, plant::RobotPort& robot, const plant::BeltSensor& belt,
                     const Channel<VisionReport>& vision)
    : config_(config),
      model_(std::move(model)),
      timing_(timing),
      robot_(robot),
      belt_(belt),
      vision_(vision),
      streamer_(robot, config.start_position()),
      return_move_(config.return_move, timing.sample_period),
      waiting_move_(config.return_move, timing.sample_period),
      belt_speed_(config.belt) {
  // Schemes 2 and 3 leave for the waiting position from rest where the robot stands.
  if (config_.scheme != ControlScheme::home_intercept)
    waiting_move_ = planning::PointToPoint(
        move_limits(config_.start_position(), Vec3::Zero(), config_.waiting_position, events_.waiting_fit),
        timing_.sample_period);
}

planning::MoveLimits CycleTask::move_limits(const Vec3& from, const Vec3& velocity, const Vec3& to,
                                            std::optional<planning::FittedMove>& fit) const {
  if (!config_.joint_limits) return config_.return_move;
  fit = planning::fit_to_joint_limits(config_.return_move, timing_.sample_period, from, velocity, to,
                                      *config_.joint_limits);
  return fit->limits;
}

Vec3 CycleTask::rest_position() const {
  return config_.scheme == ControlScheme::wait_at_limit ? config_.waiting_position : config_.home;
}

double CycleTask::turn(const std::optional<TargetOffset>& offset) const {
  if (!config_.orient_effector) return 0.0;
  const bool tracking = phase_ == CyclePhase::wait || phase_ == CyclePhase::intercept ||
                        phase_ == CyclePhase::transition || phase_ == CyclePhase::synchronise;
  double goal = 0.0;  // the home rotation
  // The shorter way round: θ within (−π, π] of the home rotation.
  if (tracking && observation_)
    goal = std::remainder(observation_->theta + (offset ? offset->rotation : 0.0), 2 * std::numbers::pi);
  // Within the port's limit as well as the controller's own speed, so the streamer never clips it.
  const double step = std::min(config_.rotation_speed * timing_.sample_period, robot_.max_rotation_increment());
  return std::clamp(goal - streamer_.desired_rotation(), -step, step);
}

void CycleTask::begin_return(double now, const Vec3& velocity) {
  phase_ = CyclePhase::ret;
  events_.return_time = now;
  events_.return_command = streamer_.desired();
  return_move_ = planning::PointToPoint(move_limits(streamer_.desired(), velocity, rest_position(), events_.return_fit),
                                        timing_.sample_period);
  return_move_.start(velocity);
}

void CycleTask::abort(const Reason& why, double now) {
  events_.abort_reason = why;
  begin_return(now, last_increment_ / timing_.sample_period);
}

Vec3 CycleTask::track(double now, const Vec3& part, double belt_speed) {
  planning::PathInput in{k_, part, belt_speed, streamer_.desired()};
  auto step = model_->step(in);
  if (step.refusal) {
    Reason why{Reason::Code::path};
    why.path = *step.refusal;
    if (!events_.track_start_time) {
      events_.refusal = why;
      phase_ = CyclePhase::refused;
      return Vec3::Zero();
    }
    abort(why, now);
    return return_move_.step(streamer_.desired(), rest_position());
  }
  if (!events_.track_start_time && now < config_.hold_until) {
    model_->reset();
    phase_ = CyclePhase::wait;
    return Vec3::Zero();
  }
  if (!events_.track_start_time) {
    // Before the first move: the interception point must lie inside the working envelope.
    const double x_meet = part.x() + belt_speed * (timing_.preparatory_delay + step.predicted_intercept_time);
    const auto& env = config_.envelope;
    if (x_meet > env.downstream_limit) {
      events_.refusal = Reason{Reason::Code::beyond_downstream_limit};
      events_.refusal->values = {x_meet, env.downstream_limit};
      phase_ = CyclePhase::refused;
      return Vec3::Zero();
    }
    if (x_meet < env.upstream_limit) {
      // Too early: the part could only be met before it enters the envelope. Hold until it can.
      model_->reset();
      phase_ = CyclePhase::wait;
      return Vec3::Zero();
    }
    events_.track_start_time = now;
    if (config_.approach_acceleration) approach_velocity_ = Vec3::Zero();
  }
  switch (step.phase) {
    case planning::Phase::intercept: phase_ = CyclePhase::intercept; break;
    case planning::Phase::transition: phase_ = CyclePhase::transition; break;
    case planning::Phase::synchronise: phase_ = CyclePhase::synchronise; break;
  }
  if (step.phase == planning::Phase::synchronise && feedback_) {
    // (5.8): r'[k] = r[k] + u[k]. The synchronisation law closes on the accumulated command, which
    // holds the earlier corrections, so u acts as a position offset (docs/feedback.md).
    if (const auto f = feedback_->latest(); f && f->value.active) step.increment.x() += f->value.output;
  }
  step.increment = approach(step);
  if (step.interception_completed) {
    events_.interception_command_time = now;
    events_.interception_command = streamer_.desired() + step.increment;
  }
  // Synchronisation ends where the command would leave the envelope downstream.
  if (phase_ == CyclePhase::synchronise &&
      streamer_.desired().x() + step.increment.x() > config_.envelope.downstream_limit) {
    // Moving with the belt: the hand-over to the return is at its speed.
    begin_return(now, Vec3(status_.latest() ? status_.latest()->value.belt_speed : 0.0, 0.0, 0.0));
    return return_move_.step(streamer_.desired(), rest_position());
  }
  return step.increment;
}

Vec3 CycleTask::approach(const planning::PathStep& step) {
  if (!approach_velocity_) return step.increment;
  // The landing increment is never held back: it puts the command on the part.
  if (step.phase == planning::Phase::synchronise || step.interception_completed) {
    approach_velocity_.reset();
    return step.increment;
  }
  const double tau = timing_.sample_period;
  Vec3 change = step.increment / tau - *approach_velocity_;
  const double most = *config_.approach_acceleration * tau;
  if (change.norm() > most) change *= most / change.norm();
  *approach_velocity_ += change;
  return *approach_velocity_ * tau;
}

void CycleTask::step(const Release& release) {
  const double now = release.actual;
  k_ = release.index;
  const std::int64_t counts = belt_.counts();
  const BeltEstimate belt = belt_speed_.update(counts, belt_.resolution(), now);
  const double belt_speed = belt.speed;

  if (const auto r = vision_.fresh()) {
    const auto& rep = r->value;
    if (!events_.detect_time) events_.detect_time = rep.detect_time;
    if (phase_ == CyclePhase::idle) phase_ = CyclePhase::acquire;
    if (rep.stage == VisionReport::Stage::acquired && phase_ == CyclePhase::acquire) phase_ = CyclePhase::analyse;
    if (rep.stage == VisionReport::Stage::refused && phase_ <= CyclePhase::analyse) {
      events_.refusal = Reason{Reason::Code::vision};
      events_.refusal->vision = rep.refusal;
      phase_ = CyclePhase::refused;
    }
    if (rep.stage == VisionReport::Stage::analysed && rep.observation && phase_ <= CyclePhase::analyse) {
      observation_ = rep.observation;
      events_.observation_time = now;
      model_->reset();
      phase_ = CyclePhase::intercept;
    }
  }

  std::optional<Vec3> part;
  std::optional<TargetOffset> offset;
  if (target_offset_)
    if (const auto o = target_offset_->latest()) offset = o->value;
  if (observation_) {
    part = observation_->position +
           Vec3(belt_speed_.travel_since(observation_->belt_counts, belt_.resolution()), 0.0, 0.0);
    if (offset) *part += offset->offset;
  }

  // A belt running backwards takes the part away from every path planned: give up (before moving,
  // a refusal) and go back, rather than chase it.
  const bool tracking = phase_ == CyclePhase::wait || phase_ == CyclePhase::intercept ||
                        phase_ == CyclePhase::transition || phase_ == CyclePhase::synchronise;
  if (tracking && belt.reversed) {
    Reason why{Reason::Code::belt_reversed};
    why.values = {belt_speed, now};
    if (events_.track_start_time) {
      abort(why, now);
    } else {
      events_.refusal = why;
      phase_ = CyclePhase::refused;
    }
  }

  Vec3 increment = Vec3::Zero();
  // Schemes 2 and 3 move to the waiting position while the part is detected and analysed.
  const bool pre_position = (config_.scheme == ControlScheme::wait_at_limit && phase_ <= CyclePhase::analyse) ||
                            (config_.scheme == ControlScheme::wait_after_detection &&
                             (phase_ == CyclePhase::acquire || phase_ == CyclePhase::analyse));
  if (pre_position) increment = waiting_move_.step(streamer_.desired(), config_.waiting_position);
  switch (phase_) {
    case CyclePhase::wait:
    case CyclePhase::intercept:
    case CyclePhase::transition:
    case CyclePhase::synchronise: increment = track(now, *part, belt_speed); break;
    case CyclePhase::ret:
      increment = return_move_.step(streamer_.desired(), rest_position());
      if (return_move_.arrived()) {
        phase_ = events_.abort_reason ? CyclePhase::aborted : CyclePhase::done;
        events_.done_time = now;
      }
      break;
    default: break;
  }

  const auto result = streamer_.send(increment, turn(offset));
  last_increment_ = increment;
  if (result.problem && !events_.fault) events_.fault = *result.problem;
  if (robot_.faulted() && !events_.fault) events_.fault = Reason{Reason::Code::robot_fault};
  events_.clipped_samples = streamer_.clipped_samples();
  status_.publish(
      CycleStatus{phase_, streamer_.desired(), part, belt_speed, streamer_.desired_rotation(), belt.innovation}, now);
}

}  // namespace workcell::control
