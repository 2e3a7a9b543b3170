#include "workcell/remote/remote_controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "workcell/control/controller.hpp"
#include "workcell/link/session.hpp"
#include "workcell/remote/cell_link.hpp"
#include "workcell/runtime/statistics.hpp"
#include "workcell/sim/recorder.hpp"

namespace workcell::remote {

namespace {

using Clock = std::chrono::steady_clock;

link::RobotConfig connect(link::Session& session, std::chrono::milliseconds limit) {
  const auto until = Clock::now() + limit;
  auto next_hello = Clock::now();
  link::Packet packet;
  while (Clock::now() < until) {
    if (Clock::now() >= next_hello) {
      session.send(link::Hello{link::Role::controller});
      next_hello = Clock::now() + std::chrono::milliseconds(200);
    }
    if (session.receive(packet, std::chrono::milliseconds(20)) != link::ReceiveStatus::accepted) continue;
    if (const auto* config = std::get_if<link::RobotConfig>(&packet.message)) return *config;
  }
  throw std::runtime_error("the cell did not answer (no robot configuration) within the connect timeout");
}

// The controller's tasks, released by the cell's packets in the order the simulator releases them.
class Releases {
 public:
  Releases(const control::Controller& controller, double sample_period) {
    const auto slots = controller.tasks();
    vision_ = slots[0].task;
    cycle_ = slots[1].task;
    if (slots.size() > 2) {
      feedback_ = slots[2].task;
      feedback_every_ = std::max<std::int64_t>(1, std::llround(slots[2].period / sample_period));
    }
  }
  void sensor(double t) { vision_->step({vision_index_++, t, t}); }
  void robot(double t) {
    cycle_->step({cycle_index_, t, t});
    if (feedback_ && cycle_index_ % feedback_every_ == 0) feedback_->step({cycle_index_ / feedback_every_, t, t});
    ++cycle_index_;
  }

 private:
  control::Task* vision_ = nullptr;
  control::Task* cycle_ = nullptr;
  control::Task* feedback_ = nullptr;
  std::int64_t feedback_every_ = 1;
  std::int64_t vision_index_ = 0, cycle_index_ = 0;
};

// Bad packets beside the commands, in turn: a replay of the last command, an older command sent
// again (reordered or late), a corrupted copy, a truncated one, one of another protocol version.
class Chaos {
 public:
  Chaos(link::UdpEndpoint& endpoint, link::LoopbackAddress cell, std::uint32_t budget)
      : endpoint_(endpoint), cell_(cell), budget_(budget) {}
  std::uint32_t sent() const { return sent_; }

  // After each command: its packet as it went (same stamp), and a burst of bad ones.
  void after(const link::RobotCommand& command, std::uint32_t sequence, std::uint32_t echo) {
    std::array<std::byte, link::kMaxPacketBytes> packet{};
    const auto n = link::encode(link::Stamp{sequence, 0, echo}, command, packet);
    if (n == 0) return;
    const auto bytes = std::span<std::byte>(packet).first(n);
    for (int i = 0; i < kPerCommand && sent_ < budget_; ++i) {
      std::array<std::byte, link::kMaxPacketBytes> bad{};
      std::copy(bytes.begin(), bytes.end(), bad.begin());
      std::size_t size = n;
      switch ((sent_ + static_cast<std::uint32_t>(i)) % 5) {
        case 0: break;  // replayed: a duplicate
        case 1:         // an older command again: out of order or late
          if (!older_) continue;
          std::copy(older_->begin(), older_->begin() + static_cast<std::ptrdiff_t>(older_size_), bad.begin());
          size = older_size_;
          break;
        case 2: bad[n / 2] ^= std::byte{0x10}; break;  // corrupted
        case 3: size = n - 3; break;                   // truncated
        case 4: bad[4] = std::byte{0x7f}; break;       // another version
      }
      endpoint_.send_to(cell_, std::span<const std::byte>(bad).first(size));
      ++sent_;
    }
    if (++commands_ % 4 == 0) {  // keep a command a few periods old for the reordered ones
      older_.emplace();
      std::copy(bytes.begin(), bytes.end(), older_->begin());
      older_size_ = n;
    }
  }

 private:
  static constexpr int kPerCommand = 17;  // 10,000 over a thesis cycle's 620 periods
  link::UdpEndpoint& endpoint_;
  link::LoopbackAddress cell_;
  std::uint32_t budget_;
  std::uint32_t sent_ = 0;
  std::uint64_t commands_ = 0;
  std::optional<std::array<std::byte, link::kMaxPacketBytes>> older_;
  std::size_t older_size_ = 0;
};

}  // namespace

RemoteRun run_against_cell(const sim::Scenario& s, const RemoteOptions& options) {
  if (auto issues = sim::validate(s); !issues.empty()) throw config::Error(std::move(issues));
  link::UdpEndpoint endpoint({0});
  link::Session session(endpoint, options.cell);
  CellLink cell(connect(session, options.connect_timeout));
  control::Controller controller(s.controller, cell.ports());
  const double tau_s = s.controller.timing.sample_period;
  const auto substeps = std::max<std::int64_t>(1, std::llround(tau_s / s.simulation.fine_step));
  const auto& robot = s.plant.motion_controller;
  sim::Recorder recorder(s, controller, {}, robot.preparatory_delay + robot.sample_period,
                         tau_s / static_cast<double>(substeps));
  Releases releases(controller, tau_s);
  Chaos chaos(endpoint, options.cell, options.chaos_packets);

  RemoteRun out;
  runtime::Series state_to_command(runtime::HistogramLayout{});  // recorded and read on this thread
  // The last sensor state's time, not yet recorded (a plain pair: GCC misreads an optional here).
  bool has_pending_step = false;
  double pending_step_time = 0.0;
  std::optional<sim::PlantTruth> pending_truth;
  bool started = false, running = true;
  auto last_state = Clock::now();
  const auto loss =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.link_loss_periods * tau_s));
  link::Packet packet;
  while (running) {
    const auto status = session.receive(packet, std::chrono::milliseconds(2));
    if (started && Clock::now() - last_state > loss) {
      out.link_lost = fmt::format("link lost: no robot state for {} periods ({:.1f} ms)", options.link_loss_periods,
                                  options.link_loss_periods * tau_s * 1e3);
      break;
    }
    if (status != link::ReceiveStatus::accepted) continue;
    const auto arrived = Clock::now();
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, link::CellTruth> || std::is_same_v<M, link::PartAnalysis>) {
            cell.update(m);
          } else if constexpr (std::is_same_v<M, link::SensorState>) {
            if (!started) return;
            if (has_pending_step && pending_truth) recorder.fine_step(pending_step_time, *pending_truth);
            cell.update(m);
            const double t = cell.seconds(m.sample_time_ns);
            releases.sensor(t);
            has_pending_step = true;
            pending_step_time = t;
            pending_truth = cell.truth();
          } else if constexpr (std::is_same_v<M, link::RobotState>) {
            if (!started) {
              started = true;
              cell.set_epoch(m.sample_time_ns);
            }
            last_state = arrived;
            cell.update(m);
            ++out.states;
            const double t = cell.seconds(m.sample_time_ns);
            releases.robot(t);
            link::RobotCommand command;
            command.state_sequence = packet.header.stamp.sequence;
            command.counts = cell.take_command();
            session.send(command);
            state_to_command.add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - arrived).count());
            chaos.after(command, session.last_sent(), packet.header.stamp.sequence);
            ++out.commands;
            if (has_pending_step && pending_truth) recorder.fine_step(pending_step_time, *pending_truth);
            has_pending_step = false;
            const auto registers = cell.registers();
            if (pending_truth && !recorder.sample(t, *pending_truth, {}, &registers)) running = false;
          } else if constexpr (std::is_same_v<M, link::Bye>) {
            out.link_lost = "link lost: the cell said bye";
            running = false;
          }
        },
        packet.message);
  }
  session.send(link::Bye{link::Bye::Reason::shutdown});
  state_to_command.copy_to(out.state_to_command);
  out.counters = session.counters();
  out.chaos_packets = chaos.sent();
  out.resent_commands = cell.resent_commands();
  const auto preset = cell.preset_angles();
  const bool counters = s.plant.arm.has_joints() && s.controller.counter_model && s.controller.counter_model->encoders;
  sim::PlantDetails details{cell.refusal_detail(), cell.faulted() ? "the robot reported a fault" : ""};
  out.run = recorder.finish(details, counters ? std::optional(robot::Joints(preset.data())) : std::nullopt);
  if (out.link_lost && out.run.summary.status == "timeout") {
    out.run.summary.status = "aborted";
    out.run.summary.reason = *out.link_lost;
  }
  return out;
}

}  // namespace workcell::remote
