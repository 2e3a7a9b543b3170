#include "support/cli.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include "support/paths.hpp"
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace workcell::test {

namespace fs = std::filesystem;

namespace {

// For /bin/sh: inside single quotes everything is literal except the quote itself.
std::string shell_quoted(std::string_view word) {
  std::string q = "'";
  for (const char c : word) {
    if (c == '\'')
      q += "'\\''";  // close, an escaped quote, reopen
    else
      q += c;
  }
  q += '\'';
  return q;
}

// "Suite.Name", with the '/' of parameterised tests replaced so that it is one path component.
std::string current_test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info == nullptr ? "no-test" : std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  return name;
}

}  // namespace

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TempDir::TempDir() {
  static std::atomic<int> count{0};  // one test may make several
  path_ = fs::temp_directory_path() /
          ("workcell-test-" + std::to_string(::getpid()) + "-" + current_test_name() + "-" + std::to_string(count++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;  // a destructor must not throw; a left-over folder in /tmp is harmless
  fs::remove_all(path_, ec);
}

CliRun CliTest::run(std::string_view args, const std::vector<std::string>& environment) {
  const TempDir capture;
  std::string command = "env";
  for (const auto& setting : environment) command.append(" ").append(shell_quoted(setting));
  command.append(" ").append(shell_quoted(workcell_cli())).append(" ").append(args);
  command.append(" >").append(shell_quoted((capture / "stdout").string()));
  command.append(" 2>").append(shell_quoted((capture / "stderr").string()));
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(capture / "stdout"), slurp(capture / "stderr")};
}

}  // namespace workcell::test
