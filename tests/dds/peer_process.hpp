#pragma once
// PeerProcess: runs tests/dds/dds_peer (its path is WORKCELL_DDS_PEER) with PeerOptions.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "support.hpp"

namespace workcell::dds::test {

// Kills the peer if it is still running when destroyed.
class PeerProcess {
 public:
  explicit PeerProcess(const PeerOptions& o) {
    std::vector<std::string> args = {WORKCELL_DDS_PEER,
                                     "--domain=" + std::to_string(o.domain),
                                     "--topic=" + o.topic,
                                     "--count=" + std::to_string(o.count),
                                     "--period-ns=" + std::to_string(o.qos.period.count()),
                                     "--depth=" + std::to_string(o.qos.history_depth),
                                     "--lease-periods=" + std::to_string(o.qos.lease_periods)};
    if (o.qos.reliability == Reliability::best_effort) args.push_back("--best-effort");
    if (o.qos.late_joiners_get_history) args.push_back("--transient-local");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // Cyclone's sockets are not close-on-exec: without this the peer would hold this process's.
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);
    const int failed = posix_spawn(&pid_, WORKCELL_DDS_PEER, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (failed) throw std::runtime_error("cannot start " WORKCELL_DDS_PEER);
  }
  ~PeerProcess() {
    if (pid_ > 0) {
      kill();
      wait();
    }
  }
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  // SIGKILL: the peer ends without a word to its readers, as a crashed process does.
  void kill() const { ::kill(pid_, SIGKILL); }
  // The peer's exit status, or 128 + the signal that ended it.
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = 0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = 0;
};

}  // namespace workcell::dds::test
