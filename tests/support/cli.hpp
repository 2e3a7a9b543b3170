#pragma once
// Shared by the tests that run the built `workcell` binary as a user does: a run with its exit
// status and output, and a fresh temporary folder per test.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace workcell::test {

// What one run of the binary did.
struct CliRun {
  int status = -1;  // the exit status; -1 when it did not exit normally
  std::string out;  // stdout
  std::string err;  // stderr
};

// A file's bytes; empty when it cannot be read.
std::string slurp(const std::filesystem::path& file);

// A fresh, empty folder named after the running test and this process, so that tests run in
// parallel do not share one; removed with its content when destroyed.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string string() const { return path_.string(); }
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The fixture of the CLI tests.
class CliTest : public ::testing::Test {
 protected:
  // Runs `workcell ARGS` (split as the shell splits them) with ENVIRONMENT ("NAME=VALUE") added for
  // this run only; stdout and stderr are kept apart so that JSON output can be parsed.
  static CliRun run(std::string_view args, const std::vector<std::string>& environment = {});

  const TempDir dir_;
};

}  // namespace workcell::test
