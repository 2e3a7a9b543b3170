#include "workcell/control/controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace workcell::control {

planning::ControllerTiming ControllerConfig::model_timing() const {
  if (path.delays == PathConfig::Delays::compensated) return timing;
  return {timing.sample_period, 0.0, 0.0};
}

namespace {

// Collects issues keyed by scenario key; numbers are checked in SI, reported in the key's unit.
class Checker {
 public:
  void require(bool ok, std::string key, std::string message) {
    if (!ok) issues.push_back({{}, 0, std::move(key), std::move(message)});
  }
  void positive(double v, std::string key, double unit = 1.0) {
    require(std::isfinite(v) && v > 0.0, std::move(key), fmt::format("must be a finite number > 0 (is {})", v / unit));
  }
  void non_negative(double v, std::string key, double unit = 1.0) {
    require(std::isfinite(v) && v >= 0.0, std::move(key), fmt::format("must be a finite number ≥ 0 (is {})", v / unit));
  }
  std::vector<config::Issue> issues;
};

constexpr double mm = 1e-3, ms = 1e-3;

}  // namespace

std::vector<config::Issue> ControllerConfig::validate() const {
  Checker c;
  c.require(path.model != nullptr, "path.model", "no path model");
  c.positive(path.settings.robot_speed, "path.robot_speed_mm_s", mm);
  if (path.model && path.model->elliptical) {
    c.non_negative(path.settings.lead, "path.lead_mm", mm);
    c.require(path.settings.segments >= 1 && path.settings.segments <= 32, "path.segments", "must be 1 to 32");
  }
  if (path.model && path.model->jerk_limited) {
    c.positive(path.settings.acceleration, "path.acceleration_mm_s2", mm);
    c.positive(path.settings.jerk, "path.jerk_mm_s3", mm);
    if (path.settings.departure_acceleration)
      c.positive(*path.settings.departure_acceleration, "path.departure_acceleration_mm_s2", mm);
    if (path.settings.departure_jerk) c.positive(*path.settings.departure_jerk, "path.departure_jerk_mm_s3", mm);
  }
  if (cycle.approach_acceleration) c.positive(*cycle.approach_acceleration, "path.approach_acceleration_mm_s2", mm);
  c.positive(timing.sample_period, "controller.sample_period_ms", ms);
  c.non_negative(timing.preparatory_delay, "controller.preparatory_delay_ms", ms);
  c.require(std::abs(timing.total_delay - (timing.sample_period + timing.preparatory_delay)) <= 0.05 * ms,
            "controller.total_delay_ms", "must equal sample_period_ms + preparatory_delay_ms (4.2)");
  const auto& env = cycle.envelope;
  c.require(std::isfinite(env.upstream_limit) && std::isfinite(env.downstream_limit) &&
                env.downstream_limit > env.upstream_limit,
            "envelope.downstream_limit_mm", "must be downstream of (greater than) upstream_limit_mm");
  c.require(all_finite(cycle.home), "robot.home_mm", "must be finite");
  if (all_finite(cycle.home) && (cycle.home.x() < env.upstream_limit || cycle.home.x() > env.downstream_limit))
    c.require(false, "robot.home_mm",
              fmt::format("home x = {:.1f} mm must lie inside the working envelope [{:.1f}, {:.1f}] mm",
                          cycle.home.x() / mm, env.upstream_limit / mm, env.downstream_limit / mm));
  c.require(all_finite(cycle.waiting_position), "supervisor.waiting_x_mm", "must be finite");
  c.positive(cycle.return_move.speed, "robot.return_speed_mm_s", mm);
  c.positive(cycle.return_move.acceleration, "robot.return_acceleration_mm_s2", mm);
  c.require(cycle.belt.window >= 1 && cycle.belt.window <= BeltEstimatorConfig::kMaxWindow,
            "controller.speed_window_samples", fmt::format("must be 1 to {}", BeltEstimatorConfig::kMaxWindow));
  c.positive(cycle.belt.speed_noise, "controller.belt_speed_noise_mm_s", mm);
  c.non_negative(cycle.belt.count_noise, "controller.belt_count_noise_mm", mm);
  c.non_negative(cycle.belt.regulation, "controller.belt_regulation_percent", 0.01);
  c.positive(cycle.belt.regulation_time_constant, "controller.belt_regulation_time_constant_s", 1.0);
  if (cycle.orient_effector) c.positive(cycle.rotation_speed, "path.rotation_speed_deg_s", units::deg);
  c.positive(vision.frame_length, "camera.frame_length_mm", mm);
  c.non_negative(vision.transfer_overhead, "camera.transfer_overhead_ms", ms);
  if (feedback) {
    const auto& f = *feedback;
    c.positive(f.sample_period, "feedback.sample_period_ms", ms);
    c.non_negative(f.gains.kc, "feedback.kc");
    c.require(f.gains.ti > 0.0, "feedback.ti_s", "must be > 0 (infinite: no integral action)");
    c.non_negative(f.gains.td, "feedback.td_s");
    c.positive(f.limits.max_output, "feedback.max_output_mm", mm);
    c.positive(f.max_step, "feedback.max_step_mm", mm);
    c.non_negative(f.engage_after, "controller.total_delay_ms", ms);
    c.non_negative(f.manoeuvre_hold, "feedback.manoeuvre_hold_ms", ms);
    c.positive(f.manoeuvre_speed_step, "feedback.manoeuvre_speed_step_mm_s", mm);
    c.require(counter_model && counter_model->encoders, "feedback.enabled",
              "the feedback reads the joint counters: it needs a PUMA arm (robot.arm = \"kinematic\" or \"dynamic\") "
              "whose controller_model has encoders (e.g. \"puma560-thesis\")");
    c.require(feedback_model.has_value(), "feedback.model", "the loop needs a robot model for its forward kinematics");
  }
  if (drift) {
    c.non_negative(drift->measure_after, "wrist_camera.measure_after_s");
    c.non_negative(drift->settle_time, "wrist_camera.settle_time_s");
    c.positive(drift->offset_speed, "wrist_camera.offset_speed_mm_s", mm);
    try {
      drift->camera.validate();
    } catch (const std::invalid_argument& e) {
      c.require(false, "wrist_camera", e.what());
    }
    c.require(drift->parts && !drift->part.empty(), "workpiece.part",
              "the wrist camera measures a library part: name it (workpiece.part)");
  }
  return c.issues;
}

namespace {

const ControllerConfig& checked(const ControllerConfig& config) {
  if (auto issues = config.validate(); !issues.empty()) throw config::Error(std::move(issues));
  return config;
}

}  // namespace

FeedbackTask make_feedback_task(const ControllerConfig& config, const plant::JointEncoderBoard& board,
                                const Channel<CycleStatus>& cycle) {
  if (!config.feedback || !config.counter_model || !config.feedback_model)
    throw std::invalid_argument("the configuration has no feedback loop");
  return FeedbackTask(*config.feedback, *config.counter_model, *config.feedback_model, board, cycle);
}

Controller::Controller(const ControllerConfig& config, ControllerPorts ports, TaskSites sites)
    : config_(checked(config)),
      vision_(sites.vision == Site::here ? std::optional<VisionTask>(std::in_place, config_.vision, ports.camera)
                                         : std::nullopt),
      vision_site_(sites.vision == Site::elsewhere ? std::optional<Channel<VisionReport>>(std::in_place)
                                                   : std::nullopt),
      cycle_(config_.cycle, config_.path.model->make(config_.path.settings, config_.model_timing()),
             config_.model_timing(), ports.robot, ports.belt, vision_reports()) {
  if (vision_) slots_.push_back({&*vision_, 0.0});
  slots_.push_back({&cycle_, config_.timing.sample_period});
  if (config_.drift) {
    if (!ports.wrist_camera) throw std::invalid_argument("the drift correction needs the wrist camera");
    drift_.emplace(*config_.drift, *ports.wrist_camera, cycle_.status(), vision_reports());
    cycle_.attach_target_offset(drift_->output());
    slots_.push_back({&*drift_, config_.timing.sample_period});
  }
  if (!config_.feedback) return;
  if (sites.feedback == Site::elsewhere) {
    cycle_.attach_feedback(feedback_site_.emplace());
    return;
  }
  if (!ports.encoders) throw std::invalid_argument("the feedback loop needs the joint encoder board");
  feedback_.emplace(make_feedback_task(config_, *ports.encoders, cycle_.status()));
  cycle_.attach_feedback(feedback_->output());
  slots_.push_back({&*feedback_, config_.feedback->sample_period});
}

const Channel<FeedbackSample>* Controller::feedback_results() const {
  if (feedback_) return &feedback_->output();
  return feedback_site_ ? &*feedback_site_ : nullptr;
}

}  // namespace workcell::control
