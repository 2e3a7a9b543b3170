#include "workcell/runtime/realtime.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace workcell::runtime {

namespace {

std::string errno_text(int error) {
  switch (error) {
    case EPERM: return "EPERM";
    case EINVAL: return "EINVAL";
    case ENOMEM: return "ENOMEM";
    case EAGAIN: return "EAGAIN";
    case ESRCH: return "ESRCH";
    default: return fmt::format("errno {}: {}", error, std::strerror(error));
  }
}

}  // namespace

std::string fifo_not_applied(int priority, int error) {
  std::string why;
  if (error == EPERM)
    why = fmt::format("EPERM: needs CAP_SYS_NICE or an rtprio limit of at least {} (ulimit -r)", priority);
  else if (error == EINVAL)
    why = fmt::format("EINVAL: SCHED_FIFO priorities are {}..{}", sched_get_priority_min(SCHED_FIFO),
                      sched_get_priority_max(SCHED_FIFO));
  else
    why = errno_text(error);
  return fmt::format("not applied: SCHED_FIFO priority {} ({})", priority, why);
}

std::string affinity_not_applied(std::span<const int> cpus, int error) {
  const std::string why =
      error == EINVAL ? "EINVAL: not among the CPUs this process may use (taskset, cgroup cpuset)" : errno_text(error);
  return fmt::format("not applied: CPU affinity {{{}}} ({})", fmt::join(cpus, ","), why);
}

std::string lock_memory_not_applied(int error) {
  std::string why;
  if (error == EPERM)
    why = "EPERM: needs CAP_IPC_LOCK";
  else if (error == ENOMEM)
    why = "ENOMEM: the memlock limit (ulimit -l) is below the process's size; raise it or grant CAP_IPC_LOCK";
  else
    why = errno_text(error);
  return fmt::format("not applied: mlockall(MCL_CURRENT|MCL_FUTURE) ({})", why);
}

std::optional<std::string> set_fifo_priority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error == 0) return std::nullopt;
  return fifo_not_applied(priority, error);
}

std::optional<std::string> set_affinity(std::span<const int> cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : cpus) {
    if (cpu < 0 || cpu >= CPU_SETSIZE) return affinity_not_applied(cpus, EINVAL);
    CPU_SET(static_cast<std::size_t>(cpu), &set);
  }
  const int error = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  if (error == 0) return std::nullopt;
  return affinity_not_applied(cpus, error);
}

std::optional<std::string> lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return std::nullopt;
  return lock_memory_not_applied(errno);
}

}  // namespace workcell::runtime
