#pragma once
// Processes `workcell run` starts for a placement over several processes: the other processes of
// the placement, and the cell emulator when no --cell is given. Each is this same executable with
// other arguments; a child still running when its owner goes is killed.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace workcell::cli {

class ChildProcess {
 public:
  // Starts /proc/self/exe with `args`; with capture_stdout, its standard output comes to
  // read_until() instead of this process's. Throws std::runtime_error when it cannot start.
  ChildProcess(std::string name, std::vector<std::string> args, bool capture_stdout);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  // The first submatch of `pattern` in the child's output; nullopt when it exits or `limit` passes
  // first. The output read is kept (output()).
  std::optional<std::string> read_until(const std::regex& pattern, std::chrono::milliseconds limit);
  // The captured output read so far and whatever else it wrote, once it has exited.
  std::string output();
  // Its exit status within `limit`, else kills it: nullopt when it was killed or died of a signal.
  std::optional<int> wait(std::chrono::milliseconds limit);

 private:
  std::string name_;
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string captured_;
  bool exited_ = false;
  std::optional<int> status_;
};

}  // namespace workcell::cli
