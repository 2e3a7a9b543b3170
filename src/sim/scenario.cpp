#include "workcell/sim/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "workcell/config/reader.hpp"
#include "workcell/feedback/smith_predictor.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/plant/arm_factory.hpp"
#include "workcell/robot/kinematics.hpp"
#include "workcell/vision/settings.hpp"

namespace workcell::sim {

using config::Range;
using units::deg;
using units::mm;
using units::ms;

namespace {

constexpr double kMaxRunTime = 3600;  // s: simulation.max_time_s, and the times of the belt's profile

// A file the scenario made the reader read, for run.json: recorded before it is read, so that a
// refused file is named too.
void record_input(Scenario& s, const std::filesystem::path& file) {
  if (std::ranges::find(s.inputs, file) == s.inputs.end()) s.inputs.push_back(file);
}

void read_conveyor(config::Table t, Scenario& s) {
  auto& c = s.plant.conveyor;
  c.nominal_speed = t.number("speed_mm_s", Range::between(0, 2000), "mm/s") * mm;
  const auto profile = t.choice_or("profile", "constant", {"constant", "steps", "stop-restart"});
  if (profile == "steps") {
    c.profile = cell::ConveyorConfig::Profile::steps;
    auto steps = t.tables("steps");
    if (steps.empty()) t.fail("steps", "profile \"steps\" needs at least one {time_s, speed_mm_s} entry");
    for (auto& st : steps) {
      const double time = st.number("time_s", Range::between(0, kMaxRunTime), "s");
      // Negative: the belt reverses (the controller gives the cycle up, docs/scenario.md).
      const double speed = st.number("speed_mm_s", Range::between(-2000, 2000), "mm/s") * mm;
      if (!c.steps.empty() && time <= c.steps.back().time) st.fail("time_s", "steps must be in increasing time order");
      c.steps.push_back({time, speed});
    }
  } else if (profile == "stop-restart") {
    c.profile = cell::ConveyorConfig::Profile::stop_restart;
    c.stop_time = t.number("stop_time_s", Range::between(0, kMaxRunTime), "s");
    c.restart_time = t.number("restart_time_s", Range::between(0, kMaxRunTime), "s");
    if (c.restart_time <= c.stop_time) t.fail("restart_time_s", "must be later than stop_time_s");
  }
  c.ripple_amplitude = t.number_or("ripple_amplitude_mm_s", 0, Range::between(0, 2000), "mm/s") * mm;
  c.ripple_period = t.number_or("ripple_period_s", 1.0, Range::between(0.01, 1000), "s");
  c.regulation_error = t.number_or("regulation_error_pct", 0, Range::between(0, 20), "%") / 100.0;
  c.regulation_time_constant = t.number_or("regulation_time_constant_s", 0.5, Range::between(0.01, 1000), "s");
  if (auto a = t.optional_number("max_acceleration_mm_s2", Range::between(1, 1e6), "mm/s²"))
    c.max_acceleration = *a * mm;
  c.seed = static_cast<std::uint64_t>(t.integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  c.centreline_y = t.number_or("centreline_y_mm", 0, Range::between(-5000, 5000), "mm") * mm;
  c.surface_z = t.number_or("surface_z_mm", 0, Range::between(-5000, 5000), "mm") * mm;
}

void read_camera(config::Table& root, Scenario& s) {
  auto cam = root.table("camera");
  auto& camera = s.plant.camera;
  camera.station_x = cam.number("station_x_mm", Range::between(-10000, 10000), "mm") * mm;
  camera.frame_length = cam.number_or("frame_length_mm", 46, Range::between(1, 1000), "mm") * mm;
  camera.transfer_overhead = cam.number_or("transfer_overhead_ms", 14, Range::between(0, 1000), "ms") * ms;
  // The controller's vision task knows its camera as it is.
  s.controller.vision = {camera.frame_length, camera.transfer_overhead};
  if (auto det = root.optional_table("detector"))
    camera.detector_offset = det->number_or("offset_mm", 18, Range::between(-1000, 1000), "mm") * mm;
  if (auto v = root.optional_table("vision")) {
    auto& p = s.plant;
    p.vision_source = v->choice_or("source", "ground-truth", {"ground-truth", "camera"}) == "camera"
                          ? VisionSource::camera
                          : VisionSource::ground_truth;
    const auto parts_file = v->string_or("parts_file", "");  // "": the data directory's
    p.station = std::make_shared<const vision::StationConfig>(vision::read_station_config(*v));
    if (p.vision_source == VisionSource::camera) {
      try {
        const auto file = vision::PartsLibrary::named_file(s.source, parts_file);
        record_input(s, file);
        p.parts = std::make_shared<const vision::PartsLibrary>(vision::PartsLibrary::load(file));
      } catch (const std::invalid_argument& e) {
        v->fail("parts_file", e.what());
      } catch (const config::Error& e) {
        for (const auto& issue : e.issues()) root.fail("vision", issue.to_string());
      }
    }
    auto& vis = p.vision;
    vis.processing_per_frame = v->number_or("processing_ms_per_frame", 29.3, Range::between(0, 10000), "ms") * ms;
    vis.matching_time = v->number_or("matching_ms", 15, Range::between(0, 10000), "ms") * ms;
    vis.position_noise = v->number_or("position_noise_mm", 0, Range::between(0, 100), "mm") * mm;
    vis.orientation_noise = v->number_or("orientation_noise_deg", 0, Range::between(0, 180), "deg") * deg;
    vis.seed = static_cast<std::uint64_t>(v->integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  }
}

void read_workpiece(config::Table w, Scenario& s) {
  auto& p = s.plant.workpiece;
  p.part = w.string_or("part", "");
  p.lateral = w.number("lateral_mm", Range::between(-1000, 1000), "mm") * mm;
  p.height = w.number("height_mm", Range::between(-1000, 1000), "mm") * mm;
  p.theta = w.number_or("theta_deg", 0, Range::between(-360, 360), "deg") * deg;
  p.length = w.number_or("length_mm", 100, Range::between(1, 1000), "mm") * mm;
  p.width = w.number_or("width_mm", 50, Range::between(1, 1000), "mm") * mm;
  p.leading_extent = 0.5 * p.length;
  if (s.plant.vision_source == VisionSource::camera) {
    // The camera sees the library part: its outline, not length_mm, sets the frames and the detector.
    if (p.part.empty()) w.fail("part", "the camera needs the part's name in the parts library");
    if (w.has("length_mm") || w.has("width_mm"))
      w.fail(w.has("length_mm") ? "length_mm" : "width_mm", "the library part's outline sets its size with the camera");
    if (s.plant.parts && !p.part.empty()) {
      try {
        const auto extent = s.plant.parts->get(p.part).extent_along(p.theta);
        p.length = extent.length_mm * mm;
        p.leading_extent = extent.leading_mm * mm;
      } catch (const std::invalid_argument& e) {
        w.fail("part", e.what());
      }
    }
  }
  const double detector_x = s.plant.camera.station_x + s.plant.camera.detector_offset;
  // The default is not range-checked: it is made of keys that are, and a key not in the file
  // cannot be blamed.
  p.start_x = detector_x - p.leading_extent - 100 * mm;
  if (w.has("start_x_mm")) p.start_x = w.number("start_x_mm", Range::between(-10000, 10000), "mm") * mm;
  if (std::isfinite(p.start_x) && p.start_x + p.leading_extent >= detector_x)
    w.fail("start_x_mm", fmt::format("the part must start upstream of the detector at x = {:.1f} mm "
                                     "(its leading edge is at {:.1f} mm)",
                                     detector_x / mm, (p.start_x + p.leading_extent) / mm));
}

// A robot file by name or path (from the scenario's folder), with `tool_mm` appended to its tool
// transform; loaded only when the arm needs it, but its keys are always read so a scenario can
// switch arms with --set.
std::optional<robot::RobotModel> read_robot_model(config::Table& r, Scenario& s, std::string_view name_key,
                                                  std::string_view fallback, std::string_view tool_key, bool needed) {
  const std::string name = r.string_or(name_key, fallback);
  const auto tool = r.optional_numbers(tool_key, 3, Range::between(-2000, 2000), "mm");
  if (!needed) return std::nullopt;
  try {
    const auto file = robot::resolve_named_robot(name, s.source);
    record_input(s, file);
    auto model = robot::load_robot(file);
    if (tool)
      model.tool = model.tool * robot::Pose{robot::Mat3::Identity(), Vec3((*tool)[0], (*tool)[1], (*tool)[2]) * mm};
    return model;
  } catch (const std::invalid_argument& e) {
    r.fail(name_key, e.what());
  }
  return std::nullopt;
}

void read_robot(config::Table r, Scenario& s) {
  auto& arm = s.plant.arm;
  const auto kind = r.choice_or("arm", "cartesian-point", {"cartesian-point", "kinematic", "dynamic"});
  arm.kind = kind == "kinematic" ? plant::ArmKind::kinematic
             : kind == "dynamic" ? plant::ArmKind::dynamic
                                 : plant::ArmKind::cartesian_point;
  const bool joints = arm.has_joints();
  arm.model = read_robot_model(r, s, "model", "puma560", "tool_mm", joints);
  arm.controller_model =
      read_robot_model(r, s, "controller_model", r.string_or("model", "puma560"), "controller_tool_mm", joints);
  // The counter board is described by the motion controller's nominal model: it is the controller's.
  s.controller.counter_model = arm.controller_model;
  try {
    const auto f = robot::ConfigurationFilter::parse(r.string_or("posture", "ruf"));
    if (!f.right || !f.up || !f.flip) r.fail("posture", "give all three letters: l|r, u|d, n|f (e.g. \"ruf\")");
    arm.posture = {f.right.value_or(true), f.up.value_or(true), f.flip.value_or(false)};
  } catch (const std::invalid_argument& e) {
    r.fail("posture", e.what());
  }
  arm.payload = r.number_or("payload_kg", 0.0, Range::between(0, 50), "kg");
  auto& cycle = s.controller.cycle;
  const auto home = r.numbers("home_mm", 3, Range::between(-5000, 5000), "mm");
  cycle.home = Vec3(home[0], home[1], home[2]) * mm;
  cycle.return_move.speed = r.number_or("return_speed_mm_s", 200, Range::between(0, 5000).with_lo_open(), "mm/s") * mm;
  cycle.return_move.acceleration =
      r.number_or("return_acceleration_mm_s2", 1000, Range::between(0, 1e5).with_lo_open(), "mm/s²") * mm;
}

void read_timing(config::Table& root, Scenario& s) {
  auto& c = s.controller.timing;
  if (auto t = root.optional_table("controller")) {
    c.sample_period = t->number_or("sample_period_ms", 28.8, Range::between(0.1, 1000), "ms") * ms;
    c.preparatory_delay = t->number_or("preparatory_delay_ms", 67.3, Range::between(0, 10000), "ms") * ms;
    c.total_delay = c.sample_period + c.preparatory_delay;
    if (auto ta = t->optional_number("total_delay_ms", Range::between(0, 10000), "ms")) {
      // τa = τd + τs (4.2): a value that disagrees is a typo, not a third parameter.
      if (std::abs(*ta * ms - c.total_delay) > 0.05 * ms)
        t->fail("total_delay_ms", fmt::format("must equal sample_period_ms + preparatory_delay_ms = {:.2f} ms (4.2)",
                                              c.total_delay / ms));
    }
    auto& belt = s.controller.cycle.belt;
    belt.window =
        static_cast<int>(t->integer_or("speed_window_samples", 1, 1, control::BeltEstimatorConfig::kMaxWindow));
    belt.method = t->choice_or("belt_estimator", "window", {"window", "kalman"}) == "kalman"
                      ? control::BeltEstimatorConfig::Method::kalman
                      : control::BeltEstimatorConfig::Method::window;
    belt.speed_noise =
        t->number_or("belt_speed_noise_mm_s", 3, Range::between(0, 1e4).with_lo_open(), "mm/s per √s") * mm;
    belt.count_noise = t->number_or("belt_count_noise_mm", 0, Range::between(0, 100), "mm") * mm;
    belt.regulation = t->number_or("belt_regulation_percent", 0, Range::between(0, 50), "%") / 100;
    belt.regulation_time_constant =
        t->number_or("belt_regulation_time_constant_s", 0.5, Range::between(0, 1e3).with_lo_open(), "s");
  } else {
    c.total_delay = c.sample_period + c.preparatory_delay;
  }
  auto& m = s.plant.motion_controller;
  m.sample_period = c.sample_period;  // the ALTER port's clock is the controller's
  m.preparatory_delay = c.preparatory_delay;
  if (auto t = root.optional_table("motion_controller")) {
    m.preparatory_delay =
        t->number_or("preparatory_delay_ms", c.preparatory_delay / ms, Range::between(0, 10000), "ms") * ms;
    m.quantum = t->number_or("alter_quantum_mm", 0.01, Range::between(1e-9, 10).with_lo_open(), "mm") * mm;
    m.max_speed = t->number_or("max_speed_mm_s", 1000, Range::between(1, 10000), "mm/s") * mm;
    m.rotation_quantum =
        t->number_or("alter_rotation_quantum_deg", 0.001, Range::between(1e-9, 10).with_lo_open(), "deg") * deg;
    m.max_rotation_speed = t->number_or("max_rotation_speed_deg_s", 180, Range::between(1, 10000), "deg/s") * deg;
    m.scale_error = t->number_or("scale_error_pct", 0.0, Range::between(-10, 10), "%") / 100.0;
    s.simulation.fine_step = t->number_or("fine_step_ms", 1.0, Range::between(0.01, 28.8), "ms") * ms;
  } else {
    m.quantum = 0.01 * mm;
    m.max_speed = 1.0;
  }
}

void read_path(config::Table p, Scenario& s) {
  auto& path = s.controller.path;
  std::vector<std::string> names;
  for (const auto& type : planning::path_model_types()) names.emplace_back(type.name);
  path.model = planning::find_path_model(p.choice("model", names));
  if (!path.model) path.model = &planning::path_model_types().front();  // the error is recorded
  auto& settings = path.settings;
  settings.robot_speed = p.number("robot_speed_mm_s", Range::between(0, 5000).with_lo_open(), "mm/s") * mm;
  path.delays = p.choice_or("delays", "compensated", {"compensated", "ignored"}) == "ignored"
                    ? control::PathConfig::Delays::ignored
                    : control::PathConfig::Delays::compensated;
  if (path.model->elliptical) {
    settings.lead = p.number_or("lead_mm", 10, Range::between(0, 1000), "mm") * mm;
    settings.solver = p.choice_or("solver", "exact", {"exact", "linearised"}) == "linearised"
                          ? planning::EllipseSolver::linearised
                          : planning::EllipseSolver::exact;
    settings.segments = static_cast<int>(p.integer_or("segments", 3, 1, 32));
  }
  if (path.model->jerk_limited) {
    settings.acceleration =
        p.number_or("acceleration_mm_s2", 1000, Range::between(0, 1e6).with_lo_open(), "mm/s²") * mm;
    settings.jerk = p.number_or("jerk_mm_s3", 20000, Range::between(0, 1e8).with_lo_open(), "mm/s³") * mm;
    if (const auto a =
            p.optional_number("departure_acceleration_mm_s2", Range::between(0, 1e6).with_lo_open(), "mm/s²"))
      settings.departure_acceleration = *a * mm;
    if (const auto j = p.optional_number("departure_jerk_mm_s3", Range::between(0, 1e8).with_lo_open(), "mm/s³"))
      settings.departure_jerk = *j * mm;
  }
  auto& cycle = s.controller.cycle;
  // The arm's joint limits, when its robot file gives the dynamics and the velocity limits: the
  // jerk-limited model plans within them, and every model's return is fitted to them.
  const auto& arm = s.plant.arm;
  if (arm.has_joints() && arm.model && arm.model->links && arm.model->drives && arm.model->max_velocity) {
    cycle.joint_limits = std::make_shared<planning::JointLimitCheck>(*arm.model, arm.posture, arm.payload);
    if (path.model->jerk_limited) settings.joint_limits = cycle.joint_limits;
  }
  if (const auto a = p.optional_number("approach_acceleration_mm_s2", Range::between(0, 1e6).with_lo_open(), "mm/s²"))
    cycle.approach_acceleration = *a * mm;
  cycle.orient_effector = p.boolean_or("orient_effector", false);
  cycle.rotation_speed = p.number_or("rotation_speed_deg_s", 90, Range::between(1, 10000), "deg/s") * deg;
}

void read_envelope(config::Table e, Scenario& s) {
  auto& env = s.controller.cycle.envelope;
  env.upstream_limit = e.number("upstream_limit_mm", Range::between(-10000, 10000), "mm") * mm;
  env.downstream_limit = e.number("downstream_limit_mm", Range::between(-10000, 10000), "mm") * mm;
}

// Appendix J's schemes: the waiting position is given as x, or as d/D (its distance from the camera
// over the home's distance from the camera); by default 1/3 (scheme 2) or the upstream limit (scheme 3).
void read_supervisor(config::Table& root, Scenario& s) {
  auto& c = s.controller.cycle;
  c.waiting_position = c.home;
  auto t = root.optional_table("supervisor");
  if (!t) return;
  const auto scheme = t->integer_or("scheme", 1, 1, 3);
  c.scheme = static_cast<control::ControlScheme>(scheme);
  const auto& camera = s.plant.camera;
  const double d_home = c.home.x() - camera.station_x;
  const auto x = t->optional_number("waiting_x_mm", Range::between(-10000, 10000), "mm");
  const auto fraction = t->optional_number("waiting_fraction", Range::between(0, 1), "(d/D)");
  if (x && fraction) t->fail("waiting_fraction", "give waiting_x_mm or waiting_fraction, not both");
  if (x) {
    c.waiting_position.x() = *x * mm;
  } else if (fraction) {
    c.waiting_position.x() = camera.station_x + *fraction * d_home;
  } else {
    c.waiting_position.x() = scheme == 3 ? c.envelope.upstream_limit : camera.station_x + d_home / 3.0;
  }
  const auto& env = c.envelope;
  if (scheme > 1 &&
      (c.waiting_position.x() < env.upstream_limit - 1e-9 || c.waiting_position.x() > env.downstream_limit))
    t->fail(x ? "waiting_x_mm" : "waiting_fraction",
            fmt::format("the waiting position x = {:.1f} mm lies outside the working envelope [{:.1f}, {:.1f}] mm",
                        c.waiting_position.x() / mm, env.upstream_limit / mm, env.downstream_limit / mm));
}

// Chapter 5's loop: the PID (5.7), its limits, and the measurement's own timing.
void read_feedback(config::Table& root, Scenario& s) {
  auto f = root.optional_table("feedback");
  if (!f) return;
  const bool enabled = f->boolean_or("enabled", true);
  control::FeedbackConfig c;
  c.gains.kc = f->number_or("kc", 0.6, Range::between(0, 100), "");
  c.gains.ti = f->number_or("ti_s", std::numeric_limits<double>::infinity(), Range::above(0), "s (omit: no integral)");
  c.gains.td = f->number_or("td_s", 0.0, Range::between(0, 100), "s");
  c.limits.max_output = f->number_or("max_output_mm", 20.0, Range::above(0), "mm") * mm;
  c.max_step = f->number_or("max_step_mm", 1.0, Range::above(0), "mm per sample") * mm;
  c.engage_after = s.controller.timing.total_delay;
  c.manoeuvre_hold = f->number_or("manoeuvre_hold_ms", 0.0, Range::between(0, 1000), "ms (0: never held)") * ms;
  c.manoeuvre_speed_step = f->number_or("manoeuvre_speed_step_mm_s", 10.0, Range::above(0), "mm/s per sample") * mm;
  c.sample_period =
      f->number_or("sample_period_ms", s.controller.timing.sample_period / ms, Range::between(1, 1000), "ms") * ms;
  s.plant.encoder_delay = f->number_or("delay_ms", 0.0, Range::between(0, 1000), "ms") * ms;
  if (auto p = f->optional_table("predictor")) {
    feedback::LoopPredictorModel m;
    m.delay = static_cast<int>(p->integer("delay_samples", 1, feedback::LoopPredictorModel::kMaxTaps - 1));
    m.b = p->numbers("b", 0, Range::between(-10, 10));
    if (p->has("a")) m.a = p->numbers("a", 0, Range::between(-10, 10));
    if (const auto problem = m.problem())
      p->fail(problem->field == "delay" ? "delay_samples" : problem->field, problem->message);
    c.predictor = std::move(m);
  }
  // A calibrated forward model by default: the real arm's own; "puma560-thesis" is the thesis's
  // appendix H, whose ±0.5 mm the loop then cannot see (4.4.3.2 (b)).
  const bool use_own = !f->has("model");
  auto& controller = s.controller;
  controller.feedback_model = read_robot_model(*f, s, "model", "puma560", "tool_mm", enabled && !use_own);
  if (enabled && use_own) controller.feedback_model = s.plant.arm.model;
  if (enabled) controller.feedback = c;
}

// A pair of numbers (x, y), in mm or mm/s, or the fallback.
vision::Vec2 pair_or(config::Table& t, std::string_view key, const vision::Vec2& fallback, double bound,
                     std::string_view unit) {
  const auto v = t.optional_numbers(key, 2, Range::between(-bound, bound), unit);
  return v ? vision::Vec2((*v)[0], (*v)[1]) : fallback;
}

// The part's drift relative to the belt (appendix I): off unless the section says otherwise.
void read_drift(config::Table& root, Scenario& s) {
  auto t = root.optional_table("drift");
  if (!t) return;
  auto& d = s.plant.drift;
  const auto to_m = [](const vision::Vec2& v) { return Vec3(v.x() * mm, v.y() * mm, 0.0); };
  d.step_time = t->number_or("step_time_s", 0, Range::between(0, kMaxRunTime), "s");
  d.step = to_m(pair_or(*t, "step_mm", vision::Vec2::Zero(), 100, "mm"));
  d.step_rotation = t->number_or("step_deg", 0, Range::between(-45, 45), "deg") * deg;
  d.rate_start = t->number_or("rate_start_s", 0, Range::between(0, kMaxRunTime), "s");
  d.rate_end = t->number_or("rate_end_s", d.rate_start, Range::between(0, kMaxRunTime), "s");
  if (d.rate_end < d.rate_start) t->fail("rate_end_s", "must not be earlier than rate_start_s");
  d.rate = to_m(pair_or(*t, "rate_mm_s", vision::Vec2::Zero(), 100, "mm/s"));
  d.rotation_rate = t->number_or("rate_deg_s", 0, Range::between(-45, 45), "deg/s") * deg;
  d.vibration = t->number_or("vibration_mm", 0, Range::between(0, 50), "mm") * mm;
  d.vibration_rotation = t->number_or("vibration_deg", 0, Range::between(0, 45), "deg") * deg;
  d.vibration_time_constant = t->number_or("vibration_time_constant_s", 0.5, Range::between(0.001, 1000), "s");
  d.seed = static_cast<std::uint64_t>(t->integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
}

// The wrist camera (appendix I.3, K): the plant's, and the controller's copy with its drift task.
void read_wrist_camera(config::Table& root, Scenario& s) {
  auto t = root.optional_table("wrist_camera");
  if (!t) return;
  vision::WristCameraConfig c;
  c.columns = static_cast<int>(t->integer_or("columns", c.columns, 8, 4096));
  c.rows = static_cast<int>(t->integer_or("rows", c.rows, 8, 4096));
  const auto field = t->optional_numbers("field_mm", 2, Range::between(1, 1000), "mm");
  if (field) {
    c.field_x_mm = (*field)[0];
    c.field_y_mm = (*field)[1];
  }
  c.offset_mm = pair_or(*t, "offset_mm", c.offset_mm, 1000, "mm");
  c.mount_angle_rad = t->number_or("mount_angle_deg", 0, Range::between(-180, 180), "deg") * deg;
  c.recharge_s = t->number_or("recharge_s", c.recharge_s, Range::between(0, 600), "s");
  c.render.noise_probability = t->number_or("noise_probability", 0, Range::between(0, 0.5), "");
  control::DriftCorrectionConfig d;
  d.measure_after = t->number_or("measure_after_s", d.measure_after, Range::between(0, kMaxRunTime), "s");
  d.settle_time = t->number_or("settle_time_s", d.settle_time, Range::between(0, 60), "s");
  d.offset_speed = t->number_or("offset_speed_mm_s", 100, Range::between(1, 1000), "mm/s") * mm;
  d.apply = t->boolean_or("correct", true);
  auto& p = s.plant;
  if (!p.parts) {
    try {
      const auto file = vision::PartsLibrary::default_file();
      record_input(s, file);
      p.parts = std::make_shared<const vision::PartsLibrary>(vision::PartsLibrary::load(file));
    } catch (const config::Error& e) {
      for (const auto& issue : e.issues()) root.fail("wrist_camera", issue.to_string());
    }
  }
  if (p.workpiece.part.empty()) {
    root.table("workpiece").fail("part", "the wrist camera measures a library part: name it");
  } else if (p.parts) {
    try {
      p.parts->get(p.workpiece.part);
    } catch (const std::invalid_argument& e) {
      root.table("workpiece").fail("part", e.what());
    }
  }
  d.camera = c;
  d.parts = p.parts;
  d.part = p.workpiece.part;
  p.wrist_camera = c;
  s.controller.drift = d;
}

Scenario read(config::Document& doc) {
  Scenario s;
  s.source = doc.source_name();
  auto root = doc.root();
  s.name = doc.name();
  s.description = root.string_or("description", "");
  read_conveyor(root.table("conveyor"), s);
  if (auto e = root.optional_table("belt_encoder")) {
    s.plant.encoder_resolution = e->number_or("resolution_mm", 0.1, Range::between(1e-4, 10), "mm") * mm;
    s.plant.encoder_scale_error = e->number_or("scale_error_pct", 0.0, Range::between(-10, 10), "%") / 100.0;
  }
  read_camera(root, s);
  read_workpiece(root.table("workpiece"), s);
  read_envelope(root.table("envelope"), s);
  read_robot(root.table("robot"), s);
  read_timing(root, s);
  read_path(root.table("path"), s);
  read_supervisor(root, s);
  read_feedback(root, s);
  read_drift(root, s);
  read_wrist_camera(root, s);
  const auto& arm = s.plant.arm;
  const Vec3& home = s.controller.cycle.home;
  if (arm.has_joints() && arm.model && arm.controller_model && all_finite(home)) {
    // The robot must be able to stand at home pointing down in its posture.
    auto robot_table = root.table("robot");
    try {
      if (const auto why = plant::make_arm(arm)->reset(home)) robot_table.fail("home_mm", *why);
    } catch (const std::invalid_argument& e) {
      robot_table.fail("arm", e.what());
    }
  }
  if (auto sim = root.optional_table("simulation")) {
    auto& c = s.simulation;
    c.max_time = sim->number_or("max_time_s", 60, Range::between(0, kMaxRunTime).with_lo_open(), "s");
    c.interception_tolerance =
        sim->number_or("interception_tolerance_mm", c.interception_tolerance / mm, Range::between(0.01, 1000), "mm") *
        mm;
    c.sync_tolerance =
        sim->number_or("sync_tolerance_mm", c.sync_tolerance / mm, Range::between(0.01, 1000), "mm") * mm;
    c.max_fine_steps = sim->integer_or("max_fine_steps", c.max_fine_steps, 1, std::int64_t{1} << 50);
    c.max_memory_mb = sim->number_or("max_memory_mb", c.max_memory_mb, Range::between(1, 1e7), "MB");
  }
  if (auto out = root.optional_table("output")) {
    s.output.directory = out->string_or("directory", s.output.directory);
    s.output.html_report = out->boolean_or("html_report", true);
    s.output.settling_time = out->number_or("settling_time_s", 0.5, Range::between(0, 60), "s");
    s.output.trace_rows = out->integer_or("trace_rows", s.output.trace_rows, 16, 10'000'000);
  }
  // The rules on the structs themselves, each reported at its key's line.
  for (auto& issue : validate(s)) {
    const auto dot = issue.key.find('.');
    const auto section = issue.key.substr(0, dot);
    if (auto t = root.optional_table(section); t && dot != std::string::npos)
      t->fail(issue.key.substr(dot + 1), issue.message);
    else
      root.fail(issue.key, issue.message);  // a default: the key has no line, but it is named
  }
  doc.finish();
  return s;
}

// The rules between keys that make a cell physically possible (docs/scenario.md, "Physical
// consistency"); each problem is keyed by the key to change, its message names the others.
std::vector<config::Issue> physical_issues(const Scenario& s) {
  std::vector<config::Issue> issues;
  auto fail = [&](std::string key, std::string message) {
    issues.push_back({{}, 0, std::move(key), std::move(message)});
  };
  const auto& p = s.plant;
  const auto& c = p.conveyor;
  // The speeds the belt runs at, either way: the nominal one and every step's; a stopped belt does
  // not ripple.
  std::vector<double> running;
  if (c.nominal_speed > 0) running.push_back(c.nominal_speed);
  if (c.profile == cell::ConveyorConfig::Profile::steps)
    for (const auto& st : c.steps)
      if (st.speed != 0) running.push_back(std::abs(st.speed));
  double fastest = 0;  // m/s: the profile's top speed with the ripple and three sigmas of regulation
  if (!running.empty()) {
    const double slowest = *std::ranges::min_element(running);
    if (c.ripple_amplitude >= slowest)
      fail("conveyor.ripple_amplitude_mm_s",
           fmt::format("must be less than the belt's slowest running speed, {:g} mm/s: the ripple cannot turn the belt "
                       "round",
                       slowest / mm));
    fastest = *std::ranges::max_element(running) * (1 + 3 * c.regulation_error) + c.ripple_amplitude;
  }

  const auto& camera = p.camera;
  if (std::isfinite(p.encoder_resolution) && camera.frame_length < 10 * p.encoder_resolution)
    fail("belt_encoder.resolution_mm",
         fmt::format("must be at most a tenth of camera.frame_length_mm ({:g} mm): the frames are triggered by counts",
                     camera.frame_length / mm));
  // Thesis 2.1.1.2: t_if = l_f / v_c − t_it ≥ 0, or a frame is triggered before the last one is in.
  if (fastest > 0 && camera.frame_length / fastest < camera.transfer_overhead)
    fail("camera.frame_length_mm",
         fmt::format("the belt, at up to {:.1f} mm/s, runs {:g} mm in {:.2f} ms, less than the "
                     "camera.transfer_overhead_ms = {:g} ms a frame takes: the next frame would be triggered before "
                     "the last one is in",
                     fastest / mm, camera.frame_length / mm, camera.frame_length / fastest / ms,
                     camera.transfer_overhead / ms));

  const auto& w = p.workpiece;
  if (p.vision_source == VisionSource::ground_truth) {
    // The part must lie inside the camera's window across the belt (the thesis's camera: 265 mm).
    const auto window = p.station ? p.station->camera : vision::CameraConfig{};
    const double axis = window.axis_lateral_mm * mm, half = 0.5 * window.window_across_mm * mm;
    if (std::abs(w.lateral - axis) + 0.5 * w.width > half)
      fail("workpiece.width_mm",
           fmt::format("the part, {:g} mm wide at lateral_mm = {:g}, does not fit the camera window across the belt "
                       "({:g} to {:g} mm from the centreline)",
                       w.width / mm, w.lateral / mm, (axis - half) / mm, (axis + half) / mm));
  }

  // The robot's port refuses increments faster than its limit: the interception, the return and
  // the synchronisation with the belt must stay under it.
  const auto& m = p.motion_controller;
  const double limit = m.max_speed;
  const auto over = [&](double speed, std::string_view what) {
    if (speed > limit)
      fail("motion_controller.max_speed_mm_s",
           fmt::format("must be at least {} ({:g} mm/s): the robot's port would refuse the robot's own path, got {:g}",
                       what, speed / mm, limit / mm));
  };
  over(s.controller.path.settings.robot_speed, "path.robot_speed_mm_s");
  over(s.controller.cycle.return_move.speed, "robot.return_speed_mm_s");
  over(fastest, "the belt's fastest speed");
  const auto& cycle = s.controller.cycle;
  if (cycle.orient_effector && cycle.rotation_speed > m.max_rotation_speed)
    fail("motion_controller.max_rotation_speed_deg_s",
         fmt::format("must be at least path.rotation_speed_deg_s ({:g} deg/s): the robot's port would refuse the "
                     "effector's turn, got {:g}",
                     cycle.rotation_speed / deg, m.max_rotation_speed / deg));
  // The drift estimate aims the camera with the effector turned to the part (I.5).
  if (p.wrist_camera && !cycle.orient_effector)
    fail("path.orient_effector",
         "must be true with a wrist camera: the camera turns with the effector, which must turn to the part (I.5)");
  return issues;
}

// A run that would take longer or more memory than its limits is refused before it starts, with
// the estimate: a typo in max_time_s or fine_step_ms must not take the machine's memory.
void size_issues(const Scenario& s, std::vector<config::Issue>& issues) {
  const auto size = estimate_run_size(s);
  const auto& sim = s.simulation;
  const auto what =
      fmt::format("the run may take up to {} fine steps (max_time_s = {:g} s over a fine step of {:g} ms) "
                  "and {} samples, about {:.0f} MB",
                  size.fine_steps, sim.max_time, size.fine_step / ms, size.samples, size.memory_mb);
  const auto fail = [&](std::string message) {
    issues.push_back({{}, 0, "simulation.max_time_s", std::move(message)});
  };
  if (size.fine_steps > sim.max_fine_steps)
    fail(fmt::format("{}: more than simulation.max_fine_steps = {}; shorten max_time_s, lengthen "
                     "motion_controller.fine_step_ms, or raise simulation.max_fine_steps to run it anyway",
                     what, sim.max_fine_steps));
  else if (size.memory_mb > sim.max_memory_mb)
    fail(fmt::format("{}: more than simulation.max_memory_mb = {:g}; shorten max_time_s, lengthen "
                     "controller.sample_period_ms, or raise simulation.max_memory_mb to run it anyway",
                     what, sim.max_memory_mb));
}

}  // namespace

std::vector<config::Issue> validate(const Scenario& s) {
  auto issues = s.controller.validate();
  auto fail = [&](std::string key, std::string message) {
    issues.push_back({{}, 0, std::move(key), std::move(message)});
  };
  const auto& p = s.plant;
  if (!(p.encoder_resolution > 0.0) || !std::isfinite(p.encoder_resolution))
    fail("belt_encoder.resolution_mm", "must be a finite number > 0");
  const auto& m = p.motion_controller;
  if (!(m.sample_period > 0.0) || !std::isfinite(m.sample_period))
    fail("controller.sample_period_ms", "the ALTER port's period must be a finite number > 0");
  if (!(m.preparatory_delay >= m.sample_period) || !std::isfinite(m.preparatory_delay))
    fail("motion_controller.preparatory_delay_ms",
         fmt::format("must be at least the sample period ({:.1f} ms): the cubic of segment k needs p[k+1]",
                     m.sample_period / ms));
  if (!(m.quantum > 0.0) || !std::isfinite(m.quantum)) fail("motion_controller.alter_quantum_mm", "must be > 0");
  if (!(m.max_speed > 0.0) || !std::isfinite(m.max_speed)) fail("motion_controller.max_speed_mm_s", "must be > 0");
  if (!(m.rotation_quantum > 0.0) || !std::isfinite(m.rotation_quantum))
    fail("motion_controller.alter_rotation_quantum_deg", "must be > 0");
  if (!(m.max_rotation_speed > 0.0) || !std::isfinite(m.max_rotation_speed))
    fail("motion_controller.max_rotation_speed_deg_s", "must be > 0");
  if (p.arm.has_joints() && (!p.arm.model || !p.arm.controller_model))
    fail("robot.model", "a PUMA arm needs its robot model and its controller_model");
  if (p.vision_source == VisionSource::camera && (!p.parts || !p.station))
    fail("vision.source", "the camera needs the parts library and the station settings");
  if (!(s.simulation.fine_step > 0.0) || !std::isfinite(s.simulation.fine_step))
    fail("motion_controller.fine_step_ms", "must be a finite number > 0");
  if (!(s.simulation.max_time > 0.0) || !std::isfinite(s.simulation.max_time))
    fail("simulation.max_time_s", "must be a finite number > 0");
  for (auto& issue : physical_issues(s)) issues.push_back(std::move(issue));
  if (issues.empty()) size_issues(s, issues);  // the estimate needs sound steps
  return issues;
}

RunSize estimate_run_size(const Scenario& s) {
  const double tau_s = s.controller.timing.sample_period;
  const double substeps = std::max(1.0, std::round(tau_s / s.simulation.fine_step));
  const double max_time = s.simulation.max_time;
  RunSize size;
  size.fine_step = tau_s / substeps;
  // Doubles: an absurd run's counts are far beyond an integer's range before they are clamped.
  const double fine_steps = std::ceil(max_time / size.fine_step) + 1, samples = std::ceil(max_time / tau_s) + 1;
  constexpr double kLimit = 9e18;
  size.fine_steps = static_cast<std::int64_t>(std::min(fine_steps, kLimit));
  size.samples = static_cast<std::int64_t>(std::min(samples, kLimit));
  // A trace row: its values (13 columns, 3 for feedback, up to 25 for a PUMA and 6 for its torques)
  // and the vector's own bytes. A sample of a PUMA's counters: the registers and their time, and,
  // while the torques are computed, its joint positions.
  const bool joints = s.plant.arm.has_joints();
  const double columns = 13 + (s.controller.feedback ? 3 : 0) + (joints ? 31 : 0);
  const double row_bytes = 8 * columns + 64, counter_bytes = joints ? 12 + 8 + 48 : 0;
  const double rows = std::min(samples, static_cast<double>(s.output.trace_rows));
  size.memory_mb = (rows * row_bytes + samples * counter_bytes) / 1e6;
  return size;
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  auto doc = config::Document::from_file(file);
  for (const auto& o : overrides) doc.set(o);
  return read(doc);
}

Scenario parse_scenario(std::string_view text, const std::string& source_name,
                        const std::vector<std::string>& overrides) {
  auto doc = config::Document::from_string(text, source_name);
  for (const auto& o : overrides) doc.set(o);
  return read(doc);
}

}  // namespace workcell::sim
