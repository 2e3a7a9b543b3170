// The command line's own behaviour, the same for every sub-command: --version, and --set taking
// exactly one value so that options and positionals can come in any order.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "support/cli.hpp"
#include "support/paths.hpp"

using ::testing::HasSubstr;
using workcell::test::slurp;

namespace {

class CommandLine : public workcell::test::CliTest {};

const std::string kScenario = workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml";

TEST_F(CommandLine, VersionIsPrintedWithoutASubcommand) {
  const auto r = run("--version");
  ASSERT_EQ(r.status, 0) << r.err;
  // The commit the binary was built from: 40 hex digits (-dirty with local changes), or unknown.
  EXPECT_TRUE(std::regex_match(r.out, std::regex("workcell 0\\.1\\.0 \\(commit ([0-9a-f]{40}(-dirty)?|unknown)\\)\n")))
      << r.out;
}

TEST_F(CommandLine, OverridesMayComeBeforeTheScenario) {
  const std::string sets = "  --set conveyor.speed_mm_s=150 --set path.robot_speed_mm_s=250 ";
  const auto before = run("simulate --quiet" + sets + kScenario + " --out " + (dir_ / "before").string());
  ASSERT_EQ(before.status, 0) << before.err;
  const auto after = run("simulate --quiet " + kScenario + sets + "--out " + (dir_ / "after").string());
  ASSERT_EQ(after.status, 0) << after.err;
  const auto summary = slurp(dir_ / "before/summary.json");
  EXPECT_THAT(summary, HasSubstr("\"robot_speed_mm_s\": 250.0"));
  EXPECT_EQ(summary, slurp(dir_ / "after/summary.json"));
  // A --set without its value is an error that says so, not a scenario taken as the value.
  const auto missing = run("simulate " + kScenario + " --set");
  EXPECT_NE(missing.status, 0);
  EXPECT_THAT(missing.err, HasSubstr("--set"));
}

}  // namespace
