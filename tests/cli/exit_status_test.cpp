// Issue 16, one table of exit statuses: every command's bad input, CLI11's parse errors included,
// exits with the code docs/cli.md gives it, and says what was wrong.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "support/cli.hpp"
#include "support/paths.hpp"

namespace {

class ExitStatus : public workcell::test::CliTest {
 protected:
  // docs/cli.md's table, "| CODE | NAME | when |", by name.
  static int documented(const std::string& name) {
    static const auto table = [] {
      std::map<std::string, int> codes;
      std::istringstream doc(workcell::test::slurp(workcell::test::source_dir() + "/docs/cli.md"));
      const std::regex row(R"(\| (\d+) \| ([a-z ]+) \|.*)");
      std::smatch m;
      for (std::string line; std::getline(doc, line);)
        if (std::regex_match(line, m, row)) codes[m[2]] = std::stoi(m[1]);
      return codes;
    }();
    const auto it = table.find(name);
    if (it == table.end()) ADD_FAILURE() << "docs/cli.md has no exit status named " << name;
    return it == table.end() ? -1 : it->second;
  }
};

const std::string kScenario = workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml";
const std::string kCell = workcell::test::source_dir() + "/cells/thesis-cell.toml";
const std::string kQ = " --q-deg 0,0,0,0,0,0";

TEST_F(ExitStatus, BadInputToEveryCommandHasTheDocumentedCode) {
  const std::string image = dir_.string() + "/part.pgm";
  ASSERT_EQ(run("vision render rectangle --x-mm 0 --y-mm 0 --theta-deg 0 --out " + image).status, 0);
  // Each: the arguments, and a word the error must contain.
  const std::pair<std::string, std::string> cases[] = {
      {"", "subcommand"},
      {"frobnicate", "frobnicate"},
      {"--no-such-option simulate " + kScenario, "--no-such-option"},
      {"simulate", "scenario"},
      {"simulate " + kScenario + " --no-such-option", "--no-such-option"},
      {"simulate " + kScenario + " --set", "--set"},
      {"simulate " + kScenario + " --set conveyor.speed_mm_s=-1", "conveyor.speed_mm_s"},
      {"simulate /nonexistent.toml", "/nonexistent.toml"},
      {"run " + kScenario + " --set path.robot_speed_mm_s=-1", "path.robot_speed_mm_s"},
      {"run " + kScenario + " --fifo-priority 0", "--fifo-priority"},
      {"tune " + kScenario + " --method guess", "--method"},
      {"tune " + kScenario + " --set feedback.kc=x", "feedback.kc"},
      {"design /nonexistent.toml", "/nonexistent.toml"},
      {"design " + kCell + " --spacing 0", "--spacing"},
      {"design " + kCell + " --sweep", "--out"},
      {"experiment thesis-9", "thesis-9"},
      {"robot", "subcommand"},
      {"robot fk --model puma560 --q-deg 1,2", "--q-deg"},
      {"robot fk --model no-such-robot" + kQ, "no-such-robot"},
      {"robot ik --model puma560 --position-mm 500,0,0 --rpy-deg 0,0,0 --config lr", "contradicts"},
      {"robot rne --model puma560-thesis" + kQ + " --qd-rad-s 0,0,0,0,0,0 --qdd-rad-s2 0,0,0,0,0,0", "mass"},
      {"vision analyze " + image + " --mm-per-px 2", "--mm-per-px"},
      {"vision analyze /nonexistent.pgm --mm-per-px 2,0.7", "/nonexistent.pgm"},
      {"vision render no-such-part --x-mm 0 --y-mm 0 --theta-deg 0 --out " + image, "no-such-part"},
      {"cell serve " + kScenario + " --listen 10.0.0.1:47000", "10.0.0.1"},
      {"cell serve " + kScenario + " --set conveyor.sped_mm_s=1", "conveyor.sped_mm_s"},
  };
  const int bad_input = documented("bad input");
  EXPECT_EQ(bad_input, 2);
  for (const auto& [args, word] : cases) {
    const auto r = run(args);
    EXPECT_EQ(r.status, bad_input) << "workcell " << args << "\n" << r.err;
    EXPECT_NE(r.err.find(word), std::string::npos) << "workcell " << args << "\n" << r.err;
  }
}

TEST_F(ExitStatus, AnswersAndRunsHaveTheirDocumentedCodes) {
  EXPECT_EQ(run("--help").status, documented("ok"));
  EXPECT_EQ(run("simulate --help").status, documented("ok"));
  EXPECT_EQ(run("design " + workcell::test::source_dir() + "/cells/slow-robot.toml").status, documented("refused"));
  EXPECT_EQ(run("robot ik --model puma560 --position-mm 2000,0,0 --rpy-deg 0,0,0").status, documented("refused"));
  EXPECT_EQ(run("simulate " + workcell::test::source_dir() + "/scenarios/slow-robot-refused.toml --quiet --out " +
                dir_.string() + "/refused")
                .status,
            documented("refused"));
  std::ofstream(dir_ / "afile") << "x";  // an output directory that cannot be one
  EXPECT_EQ(run("simulate " + kScenario + " --out " + dir_.string() + "/afile").status, documented("error"));
  // The run statuses tests/cli/simulate_cli_test.cpp and tests/remote/cell_link_test.cpp check.
  EXPECT_EQ(documented("degraded"), 3);
  EXPECT_EQ(documented("failed"), 4);
  EXPECT_EQ(documented("aborted"), 6);
  EXPECT_EQ(documented("timeout"), 7);
  EXPECT_EQ(documented("fault"), 8);
}

}  // namespace
