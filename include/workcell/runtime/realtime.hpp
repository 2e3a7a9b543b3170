#pragma once
// The real-time settings an executive asks the OS for. Each is attempted once; where it is not
// permitted (no CAP_SYS_NICE / rtprio limit, no CAP_IPC_LOCK / memlock limit, a CPU outside the
// allowed set) the call returns one line saying what was not applied and why, and the run goes on
// without it: a CI machine runs the same code with ordinary scheduling.
#include <optional>
#include <span>
#include <string>

namespace workcell::runtime {

// SCHED_FIFO at `priority` for the calling thread. nullopt when applied.
std::optional<std::string> set_fifo_priority(int priority);
// Pins the calling thread to `cpus`. nullopt when applied.
std::optional<std::string> set_affinity(std::span<const int> cpus);
// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults on the way to a deadline. nullopt when applied.
std::optional<std::string> lock_memory();

// The messages above for an errno value (exposed so every branch can be tested without privileges).
std::string fifo_not_applied(int priority, int error);
std::string affinity_not_applied(std::span<const int> cpus, int error);
std::string lock_memory_not_applied(int error);

}  // namespace workcell::runtime
