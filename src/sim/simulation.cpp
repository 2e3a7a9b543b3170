#include "workcell/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>

#include "workcell/control/controller.hpp"
#include "workcell/plant/arm_factory.hpp"
#include "workcell/plant/motion_controller.hpp"
#include "workcell/robot/counter_torques.hpp"
#include "workcell/sim/executive.hpp"
#include "workcell/sim/plant_ports.hpp"

namespace workcell::sim {

std::size_t Trace::column(std::string_view name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::out_of_range(fmt::format("no trace column '{}'", name));
  return static_cast<std::size_t>(it - columns.begin());
}

namespace {

SyncErrorStats error_stats(const Trace& trace, double from) {
  SyncErrorStats st;
  const auto col = trace.column("sync_error_x_mm");
  double sum = 0, sum2 = 0, lo = 0, hi = 0;
  for (const auto& r : trace.rows) {
    if (r.time < from || std::string_view(r.phase) != "synchronise") continue;
    const double e = r.values[col] * 1e-3;
    if (st.samples == 0) lo = hi = e;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    st.max = std::max(st.max, std::abs(e));
    sum += e;
    sum2 += e * e;
    st.final = e;
    ++st.samples;
  }
  if (st.samples > 0) {
    st.mean = sum / st.samples;
    st.rms = std::sqrt(sum2 / st.samples);
    st.peak_to_peak = hi - lo;
  }
  return st;
}

// Appends tau1_thesis_nm … tau6_thesis_nm to the trace, computed from the counter readings, and
// sums them up around the interception.
std::optional<TorqueSummary> thesis_torques(const Scenario& s, const plant::Arm& arm,
                                            const std::vector<robot::CounterRegisters>& registers, Trace& trace,
                                            const Summary& sum) {
  const auto& model = s.plant.arm.model;
  if (!model || !model->links || registers.size() < 2) return std::nullopt;
  robot::DynamicsOptions options;
  options.friction = false;  // the thesis's Newton–Euler model has no friction terms
  options.motor_inertia = model->drives.has_value();
  options.payload.mass = s.plant.arm.payload;
  const robot::Dynamics dynamics(*model, options);
  const auto result = robot::torques_from_counters(*s.plant.arm.controller_model, arm.counter_start(), dynamics,
                                                   registers, s.controller.timing.sample_period);
  for (int j = 1; j <= 6; ++j) trace.columns.push_back(fmt::format("tau{}_thesis_nm", j));
  TorqueSummary out;
  if (sum.interception_time) {
    out.window_from = *sum.interception_time - 0.3;
    out.window_to = sum.sync_start_time.value_or(*sum.interception_time) + 0.3;
  }
  for (std::size_t i = 0; i < trace.rows.size(); ++i) {
    const auto& tau = result.torque[i];
    for (int j = 0; j < 6; ++j) {
      trace.rows[i].values.push_back(tau[j]);
      out.peak[static_cast<std::size_t>(j)] = std::max(out.peak[static_cast<std::size_t>(j)], std::abs(tau[j]));
    }
    const double t = trace.rows[i].time;
    if (t >= out.window_from && t <= out.window_to && std::abs(tau[0]) > std::abs(out.joint1_transient))
      out.joint1_transient = tau[0];
  }
  return out;
}

// The plant the scenario describes, and the controller's ports over it.
struct Plant {
  explicit Plant(const Scenario& s)
      : conveyor(s.plant.conveyor),
        encoder(s.plant.encoder_resolution, s.plant.encoder_resolution * (1.0 + s.plant.encoder_scale_error)),
        part(s.plant.workpiece, s.plant.conveyor.centreline_y, s.plant.conveyor.surface_z),
        detector(s.plant.camera.station_x + s.plant.camera.detector_offset),
        motion_controller(s.plant.motion_controller, s.controller.cycle.home),
        arm(plant::make_arm(s.plant.arm)),
        robot_port(motion_controller, *arm),
        belt(conveyor, encoder),
        camera(s, view) {
    if (auto why = arm->reset(s.controller.cycle.home))
      throw std::invalid_argument(fmt::format("robot home: {}", *why));
    if (arm->counters()) encoders.emplace(*arm, s.plant.encoder_delay);
  }
  // Sets what the camera station sees at time t.
  void observe(double t) {
    view.detection.reset();
    if (const auto e = detector.update(t, part.leading_edge_x(conveyor.position()), conveyor.position()))
      view.detection = plant::CameraPort::DetectorEvent{e->time, e->belt_position};
    view.belt_position = conveyor.position();
    view.belt_speed = conveyor.speed();
    view.belt_counts = belt.counts();
    view.part_target = part.target(conveyor.position());
    if (encoders) encoders->sample(t);
  }
  control::ControllerPorts ports() {
    return {robot_port, belt, camera, encoders ? &*encoders : nullptr};
  }

  cell::Conveyor conveyor;
  const cell::BeltEncoder encoder;
  const cell::Workpiece part;
  cell::Detector detector;
  plant::MotionController motion_controller;
  std::unique_ptr<plant::Arm> arm;
  CameraView view;
  SimulatedRobotPort robot_port;
  SimulatedBeltSensor belt;
  SimulatedCamera camera;
  std::optional<SimulatedEncoderBoard> encoders;
};

std::string reason_text(const control::Reason& r, const Plant& plant) {
  if (r.code == control::Reason::Code::vision) return control::describe(r, plant.camera.refusal_detail());
  if (r.code == control::Reason::Code::robot_fault) return control::describe(r, plant.arm->fault().value_or(""));
  return control::describe(r);
}

}  // namespace

// The run's state between fine steps: the plant, the controller on its ports, and what the trace
// and the summary collect.
struct Simulation::State {
  explicit State(const Scenario& s)
      : scenario(s),
        substeps(std::max<std::int64_t>(1, std::llround(s.controller.timing.sample_period / s.simulation.fine_step))),
        dt(s.controller.timing.sample_period / static_cast<double>(substeps)),
        plant(s),
        controller(s.controller, plant.ports()),
        executive(dt),
        tau_a(plant.motion_controller.total_delay()),
        max_ticks(static_cast<std::int64_t>(std::ceil(s.simulation.max_time / dt))) {
    plant.view.part_theta = s.plant.workpiece.theta;
    executive.add(controller.tasks());
    auto& trace = result.trace;
    trace.columns = {"belt_position_mm", "conveyor_speed_mm_s", "measured_speed_mm_s", "workpiece_x_mm",
                     "workpiece_y_mm",   "workpiece_z_mm",      "command_x_mm",        "command_y_mm",
                     "command_z_mm",     "effector_x_mm",       "effector_y_mm",       "effector_z_mm",
                     "sync_error_x_mm"};
    if (controller.feedback())
      trace.columns.insert(trace.columns.end(), {"measured_x_mm", "feedback_error_mm", "feedback_output_mm"});
    for (auto& c : plant.arm->trace_columns()) trace.columns.push_back(std::move(c));
    result.scenario = s;
  }

  const Scenario scenario;  // a copy: the run may outlive the caller's
  const std::int64_t substeps;
  const double dt;
  Plant plant;
  control::Controller controller;
  SteppedExecutive executive;
  const double tau_a;
  const std::int64_t max_ticks;
  RunResult result;
  std::vector<robot::CounterRegisters> registers;  // one reading per sample, for the torques
  bool capture_seen = false;
  std::optional<double> interception_time, end_time;
  std::optional<double> last_tracking_sample;  // last sample before synchronisation proper
  std::optional<double> sync_start;            // the effector reaches the first synchronisation command
  std::optional<Vec3> sync_start_point;
  std::int64_t next_tick = 0;
  bool over = false;
};

Simulation::Simulation(const Scenario& s) {
  if (auto issues = validate(s); !issues.empty()) {
    for (auto& i : issues) i.source = s.source;
    throw config::Error(std::move(issues));
  }
  state_ = std::make_unique<State>(s);
}

Simulation::~Simulation() = default;

const control::Controller& Simulation::controller() const { return state_->controller; }
std::span<const control::TaskSlot> Simulation::tasks() const { return state_->controller.tasks(); }
double Simulation::fine_step() const { return state_->dt; }
std::int64_t Simulation::samples_per_tick_period() const { return state_->substeps; }

void Simulation::sense(std::int64_t tick) {
  auto& st = *state_;
  st.plant.observe(static_cast<double>(tick) * st.dt);
  if (tick % st.substeps == 0) st.plant.motion_controller.begin_sample(tick / st.substeps);
}

bool Simulation::settle(std::int64_t tick) {
  auto& st = *state_;
  const double t = static_cast<double>(tick) * st.dt;
  auto& plant = st.plant;
  const auto& cycle = st.controller.cycle();
  auto& sum = st.result.summary;
  if (st.controller.vision().frames() > 0 && !st.capture_seen) {
    st.capture_seen = true;
    sum.true_target_at_capture = plant.view.part_target;
  }
  const auto& arm = *plant.arm;
  const auto& conveyor = plant.conveyor;
  const Vec3 effector = arm.tool_position();
  const auto& ev = cycle.events();
  if (ev.interception_command_time && !st.interception_time &&
      t >= *ev.interception_command_time + st.tau_a - 1e-12) {
    st.interception_time = t;
    sum.interception_point = effector;
  }
  if (st.sync_start && !st.sync_start_point && t >= *st.sync_start - 1e-12) st.sync_start_point = effector;
  if (tick % st.substeps == 0) {
    const auto status = cycle.status().latest()->value;
    if (status.phase == control::CyclePhase::intercept || status.phase == control::CyclePhase::transition)
      st.last_tracking_sample = t;
    if (status.phase == control::CyclePhase::synchronise && st.last_tracking_sample && !st.sync_start)
      st.sync_start = *st.last_tracking_sample + st.tau_a;
    const Vec3 target = plant.part.target(conveyor.position());
    Trace::Row row{t, control::to_string(status.phase), {}};
    row.values = {conveyor.position() * 1e3, conveyor.speed() * 1e3, status.belt_speed * 1e3,
                  target.x() * 1e3,          target.y() * 1e3,       target.z() * 1e3,
                  status.command.x() * 1e3,  status.command.y() * 1e3, status.command.z() * 1e3,
                  effector.x() * 1e3,        effector.y() * 1e3,     effector.z() * 1e3,
                  (effector.x() - target.x()) * 1e3};
    if (const auto* feedback = st.controller.feedback()) {
      const auto f = feedback->output().latest();
      row.values.push_back(f ? f->value.actual.x() * 1e3 : 0.0);
      row.values.push_back(f && f->value.active ? f->value.error * 1e3 : 0.0);
      row.values.push_back(f && f->value.active ? f->value.output * 1e3 : 0.0);
    }
    arm.append_trace_values(row.values);
    st.result.trace.rows.push_back(std::move(row));
    if (const auto* counters = arm.counters()) st.registers.push_back(counters->registers());

    // Run on until the robot has come to rest after the cycle ended (τa plus two samples).
    const auto phase = cycle.phase();
    const bool ended = phase == control::CyclePhase::done || phase == control::CyclePhase::refused ||
                       phase == control::CyclePhase::aborted;
    if (ended && !st.end_time) st.end_time = t;
    const double rest =
        phase == control::CyclePhase::refused ? 1.0 : st.tau_a + 2 * st.scenario.controller.timing.sample_period;
    if (st.end_time && t >= *st.end_time + rest) return !(st.over = true);
  }
  plant.conveyor.advance(t + st.dt);
  plant.arm->step(plant.motion_controller.setpoint(t + st.dt), st.dt);
  if (tick >= st.max_ticks) st.over = true;
  return !st.over;
}

bool Simulation::step() {
  auto& st = *state_;
  if (st.over) return false;
  const auto tick = st.next_tick++;
  sense(tick);
  st.executive.tick(tick);
  return settle(tick);
}

RunResult Simulation::finish() {
  auto& st = *state_;
  const auto& s = st.scenario;
  const auto& cycle = st.controller.cycle();
  const auto& plant = st.plant;
  const auto& arm = *plant.arm;
  auto& sum = st.result.summary;
  auto& trace = st.result.trace;
  const auto& ev = cycle.events();
  sum.model = std::string(cycle.model().name());
  sum.model_parameters = cycle.model().parameters();
  sum.settling_time = s.output.settling_time;
  sum.fine_step = st.dt;
  sum.frames = st.controller.vision().frames();
  const auto& camera = s.plant.camera;
  sum.frame_time_left = s.plant.conveyor.nominal_speed > 0
                            ? camera.frame_length / s.plant.conveyor.nominal_speed - camera.transfer_overhead
                            : std::numeric_limits<double>::infinity();
  sum.clipped_samples = ev.clipped_samples;
  sum.detect_time = ev.detect_time;
  sum.observation_time = ev.observation_time;
  sum.departure_time = ev.track_start_time;
  sum.observation = cycle.observation();
  if (st.interception_time) sum.interception_time = st.interception_time;
  if (st.sync_start_point) {
    sum.sync_start_time = st.sync_start;
    // (4.58), (4.59): the work is done from where synchronisation starts (B for MT, C for RT)
    // to the downstream limit.
    sum.productive_space = s.controller.cycle.envelope.downstream_limit - st.sync_start_point->x();
    const auto stats = error_stats(trace, *sum.sync_start_time + s.output.settling_time);
    if (stats.samples > 0) sum.sync_error = stats;
  }
  if (sum.sync_start_time && ev.return_time)
    sum.sync_end_time = *ev.return_time + s.plant.motion_controller.preparatory_delay;
  if (arm.counters()) sum.torques = thesis_torques(s, arm, st.registers, trace, sum);
  if (ev.detect_time && ev.done_time) sum.cycle_time = *ev.done_time + st.tau_a - *ev.detect_time;

  if (ev.fault) {
    sum.status = "fault";
    sum.reason = reason_text(*ev.fault, plant);
  } else if (ev.refusal) {
    sum.status = "refused";
    sum.reason = reason_text(*ev.refusal, plant);
  } else if (ev.abort_reason) {
    sum.status = "aborted";
    sum.reason = reason_text(*ev.abort_reason, plant);
  } else if (cycle.phase() == control::CyclePhase::done) {
    sum.status = "ok";
  } else {
    sum.status = "timeout";
    sum.reason = fmt::format("the cycle had not ended after max_time_s = {} s (phase: {})", s.simulation.max_time,
                             control::to_string(cycle.phase()));
  }
  return std::move(st.result);
}

RunResult simulate(const Scenario& s) {
  Simulation run(s);
  while (run.step()) {
  }
  return run.finish();
}

}  // namespace workcell::sim
