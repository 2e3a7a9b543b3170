#include "child_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace workcell::cli {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

ChildProcess::ChildProcess(std::string name, std::vector<std::string> args, bool capture_stdout)
    : name_(std::move(name)) {
  std::string exe = "/proc/self/exe";
  args.insert(args.begin(), exe);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fds[2] = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (capture_stdout) {
    if (pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error(fmt::format("{}: pipe: {}", name_, strerror(errno)));
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 1);
  }
  const int error = posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (capture_stdout) {
    close(pipe_fds[1]);
    out_fd_ = pipe_fds[0];
  }
  if (error != 0) {
    if (out_fd_ >= 0) close(out_fd_);
    throw std::runtime_error(fmt::format("cannot start the {} process: {}", name_, strerror(error)));
  }
}

ChildProcess::~ChildProcess() {
  if (!exited_) wait(std::chrono::milliseconds(0));
  if (out_fd_ >= 0) close(out_fd_);
}

std::optional<std::string> ChildProcess::read_until(const std::regex& pattern, std::chrono::milliseconds limit) {
  const auto until = Clock::now() + limit;
  std::size_t searched = 0;
  while (out_fd_ >= 0) {
    std::smatch m;
    // Whole lines only: a match must not be cut by a read.
    const auto end = captured_.rfind('\n');
    if (end != std::string::npos && end + 1 > searched) {
      const std::string lines = captured_.substr(searched, end + 1 - searched);
      if (std::regex_search(lines, m, pattern)) return m.size() > 1 ? m[1].str() : m[0].str();
      searched = end + 1;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    pollfd p{out_fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    char buffer[4096];
    const ssize_t n = read(out_fd_, buffer, sizeof buffer);
    if (n <= 0) return std::nullopt;  // it closed its output: it has exited
    captured_.append(buffer, static_cast<std::size_t>(n));
  }
  return std::nullopt;
}

std::string ChildProcess::output() {
  if (out_fd_ >= 0 && exited_) {
    char buffer[4096];
    ssize_t n;
    while ((n = read(out_fd_, buffer, sizeof buffer)) > 0) captured_.append(buffer, static_cast<std::size_t>(n));
  }
  return captured_;
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds limit) {
  if (exited_) return status_;
  const auto until = Clock::now() + limit;
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) break;
    if (r < 0) {  // not ours any more
      exited_ = true;
      return status_;
    }
    if (Clock::now() >= until) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
      exited_ = true;
      return status_;
    }
    // A child writing into a full pipe would never exit: keep reading while waiting.
    if (out_fd_ >= 0) {
      pollfd p{out_fd_, POLLIN, 0};
      if (poll(&p, 1, 0) > 0) {
        char buffer[4096];
        if (const ssize_t n = read(out_fd_, buffer, sizeof buffer); n > 0)
          captured_.append(buffer, static_cast<std::size_t>(n));
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  exited_ = true;
  if (WIFEXITED(status)) status_ = WEXITSTATUS(status);
  return status_;
}

}  // namespace workcell::cli
