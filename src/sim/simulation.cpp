#include "workcell/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>

#include "workcell/control/controller.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/plant/motion_controller.hpp"
#include "workcell/robot/counter_torques.hpp"
#include "workcell/sim/executive.hpp"
#include "workcell/sim/plant.hpp"
#include "workcell/sim/recorder.hpp"

namespace workcell::sim {

using units::mm;

std::size_t Trace::column(std::string_view name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::out_of_range(fmt::format("no trace column '{}'", name));
  return static_cast<std::size_t>(it - columns.begin());
}

namespace {

// Appends tau1_thesis_nm … tau6_thesis_nm to the trace, computed from every sample's counter
// readings, and sums them up around the interception.
std::optional<TorqueSummary> thesis_torques(const Scenario& s, const robot::Joints& counter_start,
                                            const std::vector<robot::CounterRegisters>& registers,
                                            const std::vector<double>& times, Trace& trace, const Summary& sum) {
  const auto& model = s.plant.arm.model;
  if (!model || !model->links || registers.size() < 2) return std::nullopt;
  robot::DynamicsOptions options;
  options.friction = false;  // the thesis's Newton–Euler model has no friction terms
  options.motor_inertia = model->drives.has_value();
  options.payload.mass = s.plant.arm.payload;
  const robot::Dynamics dynamics(*model, options);
  for (int j = 1; j <= 6; ++j) trace.columns.push_back(fmt::format("tau{}_thesis_nm", j));
  TorqueSummary out;
  if (sum.interception_time) {
    out.window_from = *sum.interception_time - 0.3;
    out.window_to = sum.sync_start_time.value_or(*sum.interception_time) + 0.3;
  }
  const auto stride = static_cast<std::size_t>(trace.sample_stride);
  const auto use = [&](std::size_t i, const robot::Joints& tau) {
    if (i % stride == 0 && i / stride < trace.rows.size())
      for (int j = 0; j < 6; ++j) trace.rows[i / stride].values.push_back(tau[j]);
    for (int j = 0; j < 6; ++j)
      out.peak[static_cast<std::size_t>(j)] = std::max(out.peak[static_cast<std::size_t>(j)], std::abs(tau[j]));
    const double t = times[i];
    if (t >= out.window_from && t <= out.window_to && std::abs(tau[0]) > std::abs(out.joint1_transient))
      out.joint1_transient = tau[0];
  };
  robot::for_each_torque_from_counters(*s.plant.arm.controller_model, counter_start, dynamics, registers,
                                       s.controller.timing.sample_period, use);
  return out;
}

// A cycle that ran to its end is "ok" only if it met the part where it planned to, followed it
// within the tolerance after settling, and sent every command as computed; otherwise what was not.
void judge_completed_cycle(const Scenario& s, Summary& sum) {
  const auto& sim = s.simulation;
  sum.status = "ok";
  // `failed`: the robot did not meet the part; `degraded`: it did, but did not follow it as asked.
  const auto problem = [&](std::string_view status, std::string text) {
    if (sum.status != "failed") sum.status = status;
    sum.reason += (sum.reason.empty() ? "" : "; ") + text;
  };
  if (!sum.interception_miss)
    problem("failed", "no interception was recorded");
  else if (*sum.interception_miss > sim.interception_tolerance)
    problem("failed", fmt::format("at the interception (t = {:.3f} s) the effector was {:.1f} mm from the planned "
                                  "point, more than simulation.interception_tolerance_mm = {:g} mm",
                                  sum.interception_time.value_or(0.0), *sum.interception_miss / mm,
                                  sim.interception_tolerance / mm));
  if (!sum.sync_error)
    problem("degraded",
            fmt::format("no synchronisation sample after the settling time ({:g} s) to check", s.output.settling_time));
  else if (sum.sync_error->max > sim.sync_tolerance)
    problem("degraded", fmt::format("the synchronisation error reached {:.2f} mm after settling, more than "
                                    "simulation.sync_tolerance_mm = {:g} mm",
                                    sum.sync_error->max / mm, sim.sync_tolerance / mm));
  if (sum.clipped_samples > 0 && sum.status == "ok") sum.status = "degraded";  // the reason says why, below
}

bool kalman_belt(const Scenario& s) {
  return s.controller.cycle.belt.method == control::BeltEstimatorConfig::Method::kalman;
}

std::string reason_text(const control::Reason& r, const PlantDetails& details) {
  if (r.code == control::Reason::Code::vision) return control::describe(r, details.vision_refusal);
  if (r.code == control::Reason::Code::robot_fault) return control::describe(r, details.robot_fault);
  return control::describe(r);
}

}  // namespace

Recorder::Recorder(const Scenario& s, const control::Controller& controller, std::vector<std::string> arm_columns,
                   double total_delay, double fine_step)
    : scenario_(s), controller_(controller), tau_a_(total_delay), dt_(fine_step) {
  auto& trace = result_.trace;
  trace.columns = {"belt_position_mm", "conveyor_speed_mm_s", "measured_speed_mm_s", "workpiece_x_mm", "workpiece_y_mm",
                   "workpiece_z_mm",   "command_x_mm",        "command_y_mm",        "command_z_mm",   "effector_x_mm",
                   "effector_y_mm",    "effector_z_mm",       "sync_error_x_mm"};
  if (s.controller.cycle.orient_effector)
    trace.columns.insert(trace.columns.end(), {"workpiece_theta_deg", "command_rotation_deg", "effector_rotation_deg"});
  if (controller.feedback_results())
    trace.columns.insert(trace.columns.end(), {"measured_x_mm", "feedback_error_mm", "feedback_output_mm"});
  if (kalman_belt(s)) trace.columns.push_back("belt_innovation_mm");
  for (auto& c : arm_columns) trace.columns.push_back(std::move(c));
  result_.scenario = s;
}

void Recorder::fine_step(double t, const std::function<PlantTruth()>& truth) {
  std::optional<PlantTruth> now;
  const auto get = [&]() -> const PlantTruth& { return now ? *now : now.emplace(truth()); };
  auto& sum = result_.summary;
  if (!capture_seen_) {
    const auto vision = controller_.vision_reports().latest();
    if (vision && vision->value.frames_taken > 0) {
      capture_seen_ = true;
      sum.true_target_at_capture = get().part_target;
    }
  }
  const auto& ev = controller_.cycle().events();
  if (ev.interception_command_time && !interception_time_ && t >= *ev.interception_command_time + tau_a_ - 1e-12) {
    interception_time_ = t;
    sum.interception_point = get().effector;
    if (ev.interception_command) sum.interception_miss = (get().effector - *ev.interception_command).norm();
  }
  if (sync_start_ && !sync_start_point_ && t >= *sync_start_ - 1e-12) sync_start_point_ = get().effector;
}

void Recorder::keep(Trace::Row row) {
  auto& trace = result_.trace;
  const std::int64_t sample = samples_++;
  if (sample % trace.sample_stride != 0) return;
  if (static_cast<std::int64_t>(trace.rows.size()) >= scenario_.output.trace_rows) {
    // Full: keep every second row (samples 0, 2·stride, 4·stride, …) and every second sample from now.
    std::size_t kept = 1;  // row 0 stays where it is
    for (std::size_t i = 2; i < trace.rows.size(); i += 2) trace.rows[kept++] = std::move(trace.rows[i]);
    trace.rows.resize(kept);
    trace.sample_stride *= 2;
    if (sample % trace.sample_stride != 0) return;
  }
  trace.rows.push_back(std::move(row));
}

void Recorder::add_error(double e) {
  auto& a = error_;
  auto& st = a.stats;
  if (st.samples == 0) a.lo = a.hi = e;
  a.lo = std::min(a.lo, e);
  a.hi = std::max(a.hi, e);
  st.max = std::max(st.max, std::abs(e));
  a.sum += e;
  a.sum2 += e * e;
  st.final = e;
  ++st.samples;
}

SyncErrorStats Recorder::error_stats() const {
  auto st = error_.stats;
  if (st.samples > 0) {
    st.mean = error_.sum / st.samples;
    st.rms = std::sqrt(error_.sum2 / st.samples);
    st.peak_to_peak = error_.hi - error_.lo;
  }
  return st;
}

bool Recorder::sample(double t, const PlantTruth& truth, std::span<const double> arm_values,
                      const robot::CounterRegisters* registers) {
  const auto& cycle = controller_.cycle();
  const auto status = cycle.status().latest()->value;
  if (status.phase == control::CyclePhase::intercept || status.phase == control::CyclePhase::transition)
    last_tracking_sample_ = t;
  if (status.phase == control::CyclePhase::synchronise && last_tracking_sample_ && !sync_start_)
    sync_start_ = *last_tracking_sample_ + tau_a_;
  const Vec3& target = truth.part_target;
  const Vec3& effector = truth.effector;
  Trace::Row row{t, control::to_string(status.phase), {}};
  // Room for every column, the thesis torques appended after the run included: a row's values
  // are allocated once, so a long record is not doubled by growing vectors.
  row.values.reserve(result_.trace.columns.size() + (registers ? 6 : 0));
  row.values = {truth.belt_position * 1e3,
                truth.belt_speed * 1e3,
                status.belt_speed * 1e3,
                target.x() * 1e3,
                target.y() * 1e3,
                target.z() * 1e3,
                status.command.x() * 1e3,
                status.command.y() * 1e3,
                status.command.z() * 1e3,
                effector.x() * 1e3,
                effector.y() * 1e3,
                effector.z() * 1e3,
                (effector.x() - target.x()) * 1e3};
  if (scenario_.controller.cycle.orient_effector) {
    row.values.push_back(units::to_deg(truth.part_theta));
    row.values.push_back(units::to_deg(status.command_rotation));
    row.values.push_back(units::to_deg(truth.effector_rotation));
  }
  if (const auto* feedback = controller_.feedback_results()) {
    const auto f = feedback->latest();
    row.values.push_back(f ? f->value.actual.x() * 1e3 : 0.0);
    row.values.push_back(f && f->value.active ? f->value.error * 1e3 : 0.0);
    row.values.push_back(f && f->value.active ? f->value.output * 1e3 : 0.0);
  }
  if (kalman_belt(scenario_)) row.values.push_back(status.belt_innovation * 1e3);
  row.values.insert(row.values.end(), arm_values.begin(), arm_values.end());
  keep(std::move(row));
  if (registers) {
    registers_.push_back(*registers);
    register_times_.push_back(t);
  }
  // The error statistics start once the effector has synchronised and settled (the same
  // sync_error_x_mm value as the row's).
  if (sync_start_ && status.phase == control::CyclePhase::synchronise &&
      t >= *sync_start_ + scenario_.output.settling_time)
    add_error((effector.x() - target.x()) * 1e3 * 1e-3);

  // Run on until the robot has come to rest after the cycle ended (τa plus two samples).
  const auto phase = cycle.phase();
  const bool ended = phase == control::CyclePhase::done || phase == control::CyclePhase::refused ||
                     phase == control::CyclePhase::aborted;
  if (ended && !end_time_) end_time_ = t;
  const double rest =
      phase == control::CyclePhase::refused ? 1.0 : tau_a_ + 2 * scenario_.controller.timing.sample_period;
  return !(end_time_ && t >= *end_time_ + rest);
}

RunResult Recorder::finish(const PlantDetails& details, const std::optional<robot::Joints>& counter_start) {
  const auto& s = scenario_;
  const auto& cycle = controller_.cycle();
  auto& sum = result_.summary;
  auto& trace = result_.trace;
  const auto& ev = cycle.events();
  sum.model = std::string(cycle.model().name());
  sum.model_parameters = cycle.model().parameters();
  sum.settling_time = s.output.settling_time;
  sum.fine_step = dt_;
  if (const auto vision = controller_.vision_reports().latest()) sum.frames = vision->value.frames_needed;
  const auto& camera = s.plant.camera;
  sum.frame_time_left = s.plant.conveyor.nominal_speed > 0
                            ? camera.frame_length / s.plant.conveyor.nominal_speed - camera.transfer_overhead
                            : std::numeric_limits<double>::infinity();
  sum.clipped_samples = ev.clipped_samples;
  sum.detect_time = ev.detect_time;
  sum.observation_time = ev.observation_time;
  sum.departure_time = ev.track_start_time;
  sum.observation = cycle.observation();
  if (const auto* drift = controller_.drift()) sum.drift = drift->events();
  if (interception_time_) sum.interception_time = interception_time_;
  if (sync_start_point_) {
    sum.sync_start_time = sync_start_;
    // (4.58), (4.59): the work is done from where synchronisation starts (B for MT, C for RT)
    // to the downstream limit.
    sum.productive_space = s.controller.cycle.envelope.downstream_limit - sync_start_point_->x();
    if (error_.stats.samples > 0) sum.sync_error = error_stats();
  }
  if (sum.sync_start_time && ev.return_time) {
    sum.sync_end_time = *ev.return_time + s.plant.motion_controller.preparatory_delay;
    sum.sync_end_command = ev.return_command;
  }
  if (counter_start) sum.torques = thesis_torques(s, *counter_start, registers_, register_times_, trace, sum);
  if (ev.detect_time && ev.done_time) sum.cycle_time = *ev.done_time + tau_a_ - *ev.detect_time;

  if (ev.fault) {
    sum.status = "fault";
    sum.reason = reason_text(*ev.fault, details);
  } else if (ev.refusal) {
    sum.status = "refused";
    sum.reason = reason_text(*ev.refusal, details);
  } else if (ev.abort_reason) {
    sum.status = "aborted";
    sum.reason = reason_text(*ev.abort_reason, details);
  } else if (cycle.phase() == control::CyclePhase::done) {
    judge_completed_cycle(s, sum);
  } else {
    sum.status = "timeout";
    sum.reason = fmt::format("the cycle had not ended after max_time_s = {} s (phase: {})", s.simulation.max_time,
                             control::to_string(cycle.phase()));
  }
  // A move slowed to the joints' limits, or over them even so: always said.
  const auto said = [&](const std::optional<planning::FittedMove>& fit, std::string_view move) {
    if (fit && fit->at_full_scale)
      sum.reason += fmt::format("{}{}", sum.reason.empty() ? "" : "; ", planning::describe(*fit, move));
  };
  said(ev.waiting_fit, "the move to the waiting position");
  said(ev.return_fit, "the return");
  // A clipped command is a path the robot did not follow: always said.
  if (sum.clipped_samples > 0)
    sum.reason +=
        fmt::format("{}{} samples clipped to the port's limit (motion_controller.max_speed_mm_s = {:g})",
                    sum.reason.empty() ? "" : "; ", sum.clipped_samples, s.plant.motion_controller.max_speed / mm);
  return std::move(result_);
}

// The run's state between fine steps: the plant, the controller on its ports, the record.
struct Simulation::State {
  explicit State(const Scenario& s)
      : scenario(s),
        substeps(std::max<std::int64_t>(1, std::llround(s.controller.timing.sample_period / s.simulation.fine_step))),
        dt(s.controller.timing.sample_period / static_cast<double>(substeps)),
        plant(s),
        controller(s.controller, plant.ports()),
        executive(dt),
        recorder(s, controller, plant.arm().trace_columns(), plant.motion_controller().total_delay(), dt),
        max_ticks(static_cast<std::int64_t>(std::ceil(s.simulation.max_time / dt))) {
    executive.add(controller.tasks());
  }

  const Scenario scenario;  // a copy: the run may outlive the caller's
  const std::int64_t substeps;
  const double dt;
  Plant plant;
  control::Controller controller;
  SteppedExecutive executive;
  Recorder recorder;
  const std::int64_t max_ticks;
  std::vector<double> arm_values;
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
  if (tick % st.substeps == 0) st.plant.motion_controller().begin_sample(tick / st.substeps);
}

bool Simulation::settle(std::int64_t tick) {
  auto& st = *state_;
  const double t = static_cast<double>(tick) * st.dt;
  if (tick % st.substeps != 0) {
    st.recorder.fine_step(t, [&] { return st.plant.truth(); });
  } else {
    const auto truth = st.plant.truth();
    st.recorder.fine_step(t, [&] { return truth; });
    const auto& arm = st.plant.arm();
    st.arm_values.clear();
    arm.append_trace_values(st.arm_values);
    const auto* counters = arm.counters();
    const auto registers = counters ? std::optional(counters->registers()) : std::nullopt;
    if (!st.recorder.sample(t, truth, st.arm_values, registers ? &*registers : nullptr)) return !(st.over = true);
  }
  st.plant.advance(t, st.dt);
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
  const auto& arm = st.plant.arm();
  return st.recorder.finish(st.plant.details(), arm.counters() ? std::optional(arm.counter_start()) : std::nullopt);
}

RunResult simulate(const Scenario& s) {
  Simulation run(s);
  while (run.step()) {
  }
  return run.finish();
}

}  // namespace workcell::sim
