#pragma once
// The runtime's time base: CLOCK_MONOTONIC in integer nanoseconds. It never jumps when the wall
// clock is set, and clock_nanosleep can wake on an absolute deadline of it, so release times are
// computed as epoch + k·period and never accumulate sleep errors.
#include <cstdint>

namespace workcell::runtime {

std::int64_t monotonic_ns();

// Sleeps until the absolute CLOCK_MONOTONIC time `deadline_ns` (resuming after signals); returns at
// once if it has passed.
void sleep_until_ns(std::int64_t deadline_ns);

// s from `epoch_ns` to `t_ns`: the `now` tasks are stepped with.
inline double seconds_since(std::int64_t epoch_ns, std::int64_t t_ns) {
  return static_cast<double>(t_ns - epoch_ns) * 1e-9;
}

// Tells the CPU a spin-wait is in progress (no syscall, unlike yielding).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace workcell::runtime
