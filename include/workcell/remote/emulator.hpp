#pragma once
// The cell emulator (`workcell cell serve`): the simulated cell of a scenario in real time behind
// the robot and sensor links (docs/protocol.md). It waits for a controller's Hello, sends the
// robot's configuration, then every fine step the sensor state (and the part's analysis when the
// detector fires) and every τs the robot state, applying each valid command to the period it
// answers. A command that is late, duplicated, out of order, malformed or of another version is
// counted and dropped, never applied; after `command_timeout_periods` periods without a valid
// command the robot holds and reports the fault.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "workcell/link/sequence.hpp"
#include "workcell/link/udp.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::remote {

struct EmulatorOptions {
  link::LoopbackAddress listen;  // 127.0.0.1:PORT (0: any free port)
  std::uint16_t command_timeout_periods = 2;
  std::chrono::milliseconds wait_for_controller{30'000};
  // After the controller's Bye, or this long without a packet from it once it faulted, the
  // emulator ends.
  std::chrono::milliseconds linger{1'000};
  std::optional<int> fifo_priority;
  std::vector<int> cpus;
};

// A period that ended without its command, and when the answer to its state came, if it did.
struct MissedPeriod {
  std::uint64_t period = 0;
  std::optional<double> answer_after_ms;  // from the state's sending to its command's arrival
};

struct EmulatorReport {
  link::LinkCounters counters;  // of every datagram from the controller
  std::uint64_t periods = 0;    // robot states sent
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_missed = 0;   // periods that ended without a valid command
  std::uint64_t commands_late = 0;     // valid packets answering an older state: dropped
  std::uint64_t commands_refused = 0;  // over the speed limit: the robot held
  std::vector<MissedPeriod> missed;    // the first kMissedListed of them
  static constexpr std::size_t kMissedListed = 8;
  std::optional<std::uint64_t> last_command_period;  // the robot period of the last command applied
  std::optional<std::uint64_t> stop_period;          // the robot period in which it stopped
  bool command_timeout = false;                      // the robot stopped: no valid command for N periods
  std::optional<double> timeout_time;                // s of cell time, when it stopped
  std::string end;                                   // why the emulator ended
};

// Serves until the controller says Bye or has gone silent after a fault; `listening` is called with
// the bound port before it waits for the controller. Throws std::runtime_error when no controller
// comes within wait_for_controller.
EmulatorReport serve(const sim::Scenario& scenario, const EmulatorOptions& options,
                     const std::function<void(std::uint16_t port)>& listening = {});

}  // namespace workcell::remote
