#include "workcell/remote/emulator.hpp"

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "workcell/link/session.hpp"
#include "workcell/runtime/clock.hpp"
#include "workcell/runtime/runtime.hpp"
#include "workcell/sim/plant.hpp"

namespace workcell::remote {

namespace {

// The cell, one release of its thread at a time: the plant catches up with the thread's release
// index (a late release steps the cell more than once, so cell time keeps with the clock), the
// controller's packets are taken as they came, and the cell's are sent. The controller has τs of
// wall-clock time from a robot state's sending to answer it, as with a real robot: when the cell
// catches up, it waits for that answer before opening the next period, so that its own late
// wake-ups (this is no real-time kernel) are never counted against the controller.
class EmulatedCell final : public control::Task {
 public:
  EmulatedCell(const sim::Scenario& s, link::Session& session, const EmulatorOptions& options)
      : scenario_(s),
        options_(options),
        substeps_(std::max<std::int64_t>(1, std::llround(s.controller.timing.sample_period / s.simulation.fine_step))),
        dt_(s.controller.timing.sample_period / static_cast<double>(substeps_)),
        plant_(s),
        session_(session) {}

  std::string_view name() const override { return "cell"; }

  void set_epoch(std::int64_t epoch_ns) { epoch_ns_.store(epoch_ns, std::memory_order_release); }
  std::atomic<bool>& over() { return over_; }
  const EmulatorReport& report() const { return report_; }
  double fine_step() const { return dt_; }

  link::RobotConfig config() const {
    link::RobotConfig c;
    const auto& m = scenario_.plant.motion_controller;
    c.quantum = m.quantum;
    c.sample_period = m.sample_period;
    c.max_increment = m.max_speed * m.sample_period;
    c.rotation_quantum = m.rotation_quantum;
    c.max_rotation_increment = m.max_rotation_speed * m.sample_period;
    if (const auto* board = plant_.encoders()) c.preset_angles = board->preset_angles();
    c.command_timeout_periods = options_.command_timeout_periods;
    return c;
  }

  void step(const control::Release& release) override {
    receive();
    // Catching up after a late release, take what came between the steps too.
    while (tick_ <= release.index && !over_.load(std::memory_order_relaxed)) {
      if (tick_ % substeps_ == 0) await_command();
      advance_one();
      receive();
    }
    if (ended_at_ && release.actual - *ended_at_ >= std::chrono::duration<double>(options_.linger).count())
      finish("the controller went silent after the robot stopped");
  }

 private:
  std::uint64_t stamp_ns(double t) const {
    return static_cast<std::uint64_t>(epoch_ns_.load(std::memory_order_acquire) + std::llround(t * 1e9));
  }

  void receive() {
    link::Packet packet;
    for (auto status = session_.receive(packet, std::chrono::nanoseconds(0));
         status == link::ReceiveStatus::accepted || status == link::ReceiveStatus::rejected;
         status = session_.receive(packet, std::chrono::nanoseconds(0))) {
      if (status == link::ReceiveStatus::rejected) continue;
      if (const auto* command = std::get_if<link::RobotCommand>(&packet.message)) apply(*command);
      if (std::holds_alternative<link::Bye>(packet.message)) finish("the controller said bye");
    }
    report_.counters = session_.counters();
  }

  // Before a period opens: the answer to the open one, until τs after its state went out.
  void await_command() {
    if (!state_sent_at_) return;
    const auto deadline = *state_sent_at_ + period_;
    link::Packet packet;
    for (auto now = Clock::now(); !commanded_ && !stopped_ && now < deadline; now = Clock::now()) {
      const auto status = session_.receive(packet, deadline - now);
      if (status == link::ReceiveStatus::accepted) {
        if (const auto* command = std::get_if<link::RobotCommand>(&packet.message)) apply(*command);
        if (std::holds_alternative<link::Bye>(packet.message)) finish("the controller said bye");
      } else if (status != link::ReceiveStatus::rejected) {
        break;  // nothing came
      }
    }
    report_.counters = session_.counters();
  }

  void apply(const link::RobotCommand& command) {
    // Only the answer to the state of the open period acts, once; anything else is late.
    if (command.state_sequence != open_state_sequence_ || commanded_ || stopped_) {
      ++report_.commands_late;
      if (command.state_sequence == missed_state_sequence_ && !report_.missed.empty() &&
          report_.missed.back().period == missed_period_ && !report_.missed.back().answer_after_ms)
        report_.missed.back().answer_after_ms =
            std::chrono::duration<double, std::milli>(Clock::now() - missed_state_sent_at_).count();
      return;
    }
    commanded_ = true;
    if (command.hold || command.stop) {
      last_result_ = link::CommandResult::hold_requested;
      return;
    }
    const auto reply = plant_.motion_controller().alter(command.counts);
    if (!reply.accepted()) {
      ++report_.commands_refused;
      last_result_ = link::CommandResult::over_speed_limit;
      return;
    }
    ++report_.commands_applied;
    report_.last_command_period = open_period_;
    last_result_ = link::CommandResult::applied;
    periods_without_command_ = 0;
  }

  void advance_one() {
    const std::int64_t tick = tick_++;
    const double t = static_cast<double>(tick) * dt_;
    plant_.observe(t);
    const auto& view = plant_.view();
    if (view.detection) {
      ++detections_;
      detection_ = *view.detection;
      detection_counts_ = view.belt_counts;
      // The camera station takes the part's first frame at the detector and analyses its frames.
      const auto analysis = plant_.camera().take_first_frame();
      session_.send(link::part_analysis(analysis, plant_.camera().refusal_detail(), detections_));
    }
    const auto truth = plant_.truth();
    session_.send(link::CellTruth{stamp_ns(t),
                                  truth.belt_position,
                                  truth.belt_speed,
                                  {truth.part_target.x(), truth.part_target.y(), truth.part_target.z()},
                                  {truth.effector.x(), truth.effector.y(), truth.effector.z()},
                                  truth.part_theta,
                                  truth.effector_rotation});
    link::SensorState sensor;
    sensor.sample_time_ns = stamp_ns(t);
    sensor.belt_counts = plant_.belt().counts();
    sensor.resolution = plant_.belt().resolution();
    sensor.detections = detections_;
    if (detections_ > 0) {
      sensor.detection_time_ns = stamp_ns(detection_.time);
      // The frame trigger counts the belt as the encoder does.
      sensor.detection_belt_position = static_cast<double>(detection_counts_) * sensor.resolution;
    }
    session_.send(sensor);
    if (tick % substeps_ == 0) open_period(tick / substeps_, t);
    plant_.advance(t, dt_);
  }

  void open_period(std::int64_t k, double t) {
    if (k > 0 && !commanded_ && !stopped_) {
      ++report_.commands_missed;
      last_result_ = link::CommandResult::missed;
      if (report_.missed.size() < EmulatorReport::kMissedListed) {
        report_.missed.push_back({open_period_, std::nullopt});
        missed_period_ = open_period_;
        missed_state_sequence_ = open_state_sequence_;
        missed_state_sent_at_ = state_sent_at_.value_or(Clock::now());
      }
      if (report_.commands_applied > 0 && ++periods_without_command_ >= options_.command_timeout_periods) {
        // No valid command for N periods: the robot holds (every later increment is zero) and says so.
        stopped_ = true;
        report_.command_timeout = true;
        report_.timeout_time = t;
        report_.stop_period = static_cast<std::uint64_t>(k);
        ended_at_ = t;
      }
    }
    commanded_ = false;
    open_period_ = static_cast<std::uint64_t>(k);
    plant_.motion_controller().begin_sample(k);
    link::RobotState state;
    state.cycle = static_cast<std::uint64_t>(k);
    state.sample_time_ns = stamp_ns(t);
    const bool arm_fault = plant_.arm().fault().has_value();
    state.ready = !stopped_ && !arm_fault;
    state.fault = stopped_ || arm_fault;
    state.command_timeout = stopped_;
    state.fault_code = stopped_    ? link::FaultCode::command_timeout
                       : arm_fault ? link::FaultCode::servo
                                   : link::FaultCode::none;
    state.holding = last_result_ != link::CommandResult::applied;
    state.command_result = stopped_ || arm_fault ? link::CommandResult::not_ready : last_result_;
    if (const auto* board = plant_.encoders()) state.joint_registers = board->registers();
    session_.send(state);
    state_sent_at_ = Clock::now();
    open_state_sequence_ = session_.last_sent();
    ++report_.periods;
  }

  void finish(std::string why) {
    if (over_.exchange(true)) return;
    report_.end = std::move(why);
  }

  using Clock = std::chrono::steady_clock;
  const sim::Scenario& scenario_;
  const EmulatorOptions& options_;
  const std::int64_t substeps_;
  const double dt_;
  sim::Plant plant_;
  link::Session& session_;
  std::atomic<std::int64_t> epoch_ns_{0};  // CLOCK_MONOTONIC of cell time 0, set as the thread starts
  std::int64_t tick_ = 0;
  std::uint32_t detections_ = 0;
  plant::CameraPort::DetectorEvent detection_;
  std::int64_t detection_counts_ = 0;
  std::uint32_t open_state_sequence_ = 0;
  std::optional<Clock::time_point> state_sent_at_;  // of the open period's robot state
  // The last period listed as missed, for the time its answer came.
  std::uint64_t missed_period_ = 0;
  std::uint32_t missed_state_sequence_ = 0;
  Clock::time_point missed_state_sent_at_;
  Clock::duration period_ = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(scenario_.plant.motion_controller.sample_period));
  std::uint64_t open_period_ = 0;
  bool commanded_ = false;
  bool stopped_ = false;
  std::uint16_t periods_without_command_ = 0;
  link::CommandResult last_result_ = link::CommandResult::not_ready;
  std::optional<double> ended_at_;
  std::atomic<bool> over_{false};
  EmulatorReport report_;
};

// The controller's address, from its Hello.
link::LoopbackAddress wait_for_hello(link::UdpEndpoint& endpoint, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    const auto d = endpoint.receive(std::chrono::milliseconds(100));
    if (d.status != link::Datagram::Status::received) continue;
    link::Packet packet;
    if (link::decode(d.bytes, packet) == link::DecodeStatus::ok && std::holds_alternative<link::Hello>(packet.message))
      return d.from;
  }
  throw std::runtime_error("no controller said hello within the wait");
}

}  // namespace

EmulatorReport serve(const sim::Scenario& scenario, const EmulatorOptions& options,
                     const std::function<void(std::uint16_t)>& listening) {
  if (auto issues = sim::validate(scenario); !issues.empty()) throw config::Error(std::move(issues));
  link::UdpEndpoint endpoint(options.listen);
  if (listening) listening(endpoint.local().port);
  const auto controller = wait_for_hello(endpoint, options.wait_for_controller);
  link::Session session(endpoint, controller);
  EmulatedCell cell(scenario, session, options);
  session.send(link::Hello{link::Role::robot});
  session.send(cell.config());

  runtime::Runtime rt;
  runtime::ThreadOptions thread;
  thread.name = "cell";
  thread.period = std::chrono::nanoseconds(std::llround(cell.fine_step() * 1e9));
  thread.fifo_priority = options.fifo_priority;
  thread.cpus = options.cpus;
  auto& periodic = rt.add(thread, {cell});
  rt.start();
  cell.set_epoch(rt.epoch_ns());
  while (!cell.over().load(std::memory_order_acquire) && periodic.state() == runtime::ThreadState::running)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  rt.stop();
  session.send(link::Bye{link::Bye::Reason::shutdown});
  return cell.report();
}

}  // namespace workcell::remote
