// The real-time path does not allocate: the periodic thread's loop in its steady state, the link's
// send and receive, and the controller's ports over the link. This binary replaces operator new
// (tests/support/allocation_counter.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "support/allocation_counter.hpp"
#include "workcell/link/session.hpp"
#include "workcell/remote/cell_link.hpp"
#include "workcell/runtime/clock.hpp"
#include "workcell/runtime/periodic_thread.hpp"

namespace workcell::test {
namespace {

using namespace std::chrono_literals;

class CountingTask final : public control::Task {
 public:
  std::string_view name() const override { return "count"; }
  void step(const control::Release&) override { releases.fetch_add(1, std::memory_order_relaxed); }
  std::atomic<std::int64_t> releases{0};
};

void wait_for(const std::atomic<std::int64_t>& releases, std::int64_t n) {
  for (int i = 0; i < 20000 && releases.load() < n; ++i) std::this_thread::sleep_for(1ms);
}

TEST(RealtimeAllocation, ThePeriodicLoopDoesNotAllocateOnceRunning) {
  CountingTask task;
  runtime::ThreadOptions options;
  options.name = "probe";
  options.period = 1ms;
  runtime::PeriodicThread thread(options, {task});
  thread.start(runtime::monotonic_ns() + 5'000'000);
  wait_for(task.releases, 20);
  // Only the periodic thread runs now: this thread sleeps and reads an atomic.
  const auto before = total_allocations();
  wait_for(task.releases, 220);
  const auto after = total_allocations();
  thread.request_stop();
  thread.join();
  ASSERT_GE(task.releases.load(), 220);
  EXPECT_EQ(after - before, 0) << "allocations in 200 releases of the periodic loop";
}

TEST(RealtimeAllocation, TheLinkSendsAndReceivesWithoutAllocating) {
  link::UdpEndpoint robot_end({0}), controller_end({0});
  link::Session robot(robot_end, controller_end.local()), controller(controller_end, robot_end.local());
  link::Packet packet;
  link::RobotState state;
  state.ready = true;
  auto exchange = [&] {
    ASSERT_EQ(robot.send(state), link::SendStatus::sent);
    ASSERT_EQ(controller.receive(packet, 1s), link::ReceiveStatus::accepted);
    link::RobotCommand command;
    command.state_sequence = packet.header.stamp.sequence;
    command.counts = {10, -5, 0};
    ASSERT_EQ(controller.send(command), link::SendStatus::sent);
    ASSERT_EQ(robot.receive(packet, 1s), link::ReceiveStatus::accepted);
    ++state.cycle;
  };
  for (int i = 0; i < 10; ++i) exchange();
  Counting counting;
  for (int i = 0; i < 1000; ++i) exchange();
  EXPECT_EQ(counting.count(), 0);
  EXPECT_EQ(controller.counters().accepted, 1010u);
}

TEST(RealtimeAllocation, TheControllersPortsOverTheLinkDoNotAllocate) {
  link::RobotConfig config;
  config.quantum = 1e-5;
  config.sample_period = 0.0288;
  config.max_increment = 0.0288;
  config.rotation_quantum = 1.745e-5;
  config.max_rotation_increment = 0.09;
  remote::CellLink cell(config);
  link::RobotState state;
  link::SensorState sensor;
  sensor.resolution = 1e-4;
  Counting counting;
  for (int i = 0; i < 1000; ++i) {
    state.command_result = i % 7 == 0 ? link::CommandResult::missed : link::CommandResult::applied;
    cell.update(state);
    sensor.belt_counts = i;
    cell.update(sensor);
    (void)cell.alter({{i % 50, 1, 0}, i % 30});
    (void)cell.take_command();
    (void)cell.registers();
    (void)cell.belt_position();
  }
  EXPECT_EQ(counting.count(), 0);
}

}  // namespace
}  // namespace workcell::test
