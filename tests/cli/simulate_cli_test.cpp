// The `workcell simulate` command as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/paths.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using workcell::test::slurp;

namespace {

class SimulateCli : public workcell::test::CliTest {
 protected:
  static std::string scenario(const std::string& name) {
    return workcell::test::source_dir() + "/scenarios/" + name + ".toml";
  }
  const fs::path out_ = dir_ / "out";  // made by the command, so that a test can see it was not
};

TEST_F(SimulateCli, WritesTraceSummaryAndReport) {
  const auto r = run("simulate " + scenario("thesis-cell-100") + " --out " + out_.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["model"], "minimum-time");
  for (const char* k : {"time_s", "x_mm", "y_mm", "z_mm"}) EXPECT_TRUE(summary["interception"][k].is_number()) << k;
  EXPECT_TRUE(summary["sync_start_time_s"].is_number());
  EXPECT_TRUE(summary["productive_space_mm"].is_number());
  for (const char* k : {"max", "rms", "final"}) EXPECT_TRUE(summary["sync_error_mm"][k].is_number()) << k;
  EXPECT_TRUE(summary["settling_time_s"].is_number());
  EXPECT_EQ(summary["parameters"]["robot_speed_mm_s"], 200.0);

  const auto trace = slurp(out_ / "trace.csv");
  EXPECT_THAT(trace.substr(0, trace.find('\n')),
              HasSubstr("time_s,phase,belt_position_mm,conveyor_speed_mm_s,measured_speed_mm_s,workpiece_x_mm"));
  EXPECT_THAT(trace, HasSubstr(",synchronise,"));

  const auto html = slurp(out_ / "report.html");
  EXPECT_THAT(html, HasSubstr("<svg"));
  EXPECT_THAT(html, HasSubstr("Synchronisation error"));
  EXPECT_THAT(html, HasSubstr("thesis-cell-100"));
}

TEST_F(SimulateCli, ALineScenarioWritesPartsSummaryAndRunRecord) {
  const auto r = run("simulate " + scenario("line-one-robot") + " --set line.stream.parts=3 --out " + out_.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("line-one-robot: 3 parts: 3 served, 0 missed, 0 rejected"));
  const auto parts = slurp(out_ / "parts.csv");
  EXPECT_EQ(std::count(parts.begin(), parts.end(), '\n'), 4);
  EXPECT_THAT(parts, HasSubstr(",puma,"));
  const auto summary = nlohmann::json::parse(slurp(out_ / "summary.json"));
  EXPECT_EQ(summary["line"]["parts_served"], 3);
  EXPECT_EQ(summary["robots"][0]["parts_served"], 3);
  const auto record = nlohmann::json::parse(slurp(out_ / "run.json"));
  EXPECT_EQ(record["exit_status"], 0);
  // The robot's cell file and the robot files it names are hashed too.
  std::vector<std::string> read;
  for (const auto& input : record["inputs"]) read.push_back(fs::path(input["path"].get<std::string>()).filename());
  EXPECT_THAT(read, testing::IsSupersetOf({"thesis-cell-100.toml", "puma560.toml", "puma560-thesis.toml"}));
  EXPECT_FALSE(fs::exists(out_ / "trace.csv"));
}

TEST_F(SimulateCli, ALineWithARobotOffTheBeltIsRefusedWithFileLineAndKey) {
  const auto file = scenario("line-two-robots-balanced");
  const auto r = run("simulate " + file + " --set line.belt_length_mm=2000 --out " + out_.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(file + ":26: line.robot[1].base_mm: its window [1470, 2700] mm lies outside the belt"));
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(SimulateCli, SetOverridesAScenarioKey) {
  ASSERT_EQ(
      run("simulate " + scenario("thesis-cell-100") + " --quiet --set conveyor.speed_mm_s=150 --out " + out_.string())
          .status,
      0);
  const auto trace = slurp(out_ / "trace.csv");
  EXPECT_THAT(trace, HasSubstr(",150.0000,"));  // the conveyor speed column
}

TEST_F(SimulateCli, SameRunSameBytes) {
  ASSERT_EQ(run("simulate " + scenario("regulated-belt") + " --quiet --out " + (out_ / "a").string()).status, 0);
  ASSERT_EQ(run("simulate " + scenario("regulated-belt") + " --quiet --out " + (out_ / "b").string()).status, 0);
  EXPECT_EQ(slurp(out_ / "a" / "trace.csv"), slurp(out_ / "b" / "trace.csv"));
  EXPECT_EQ(slurp(out_ / "a" / "summary.json"), slurp(out_ / "b" / "summary.json"));
}

TEST_F(SimulateCli, RefusalIsReportedWithItsExitStatus) {
  const auto r = run("simulate " + scenario("slow-robot-refused") + " --out " + out_.string());
  EXPECT_EQ(r.status, 5) << r.err;  // docs/formats.md: refused
  EXPECT_THAT(r.out, HasSubstr("refused"));
  const auto summary = nlohmann::json::parse(slurp(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "refused");
  EXPECT_THAT(summary["reason"].get<std::string>(), HasSubstr("appendix D"));
}

TEST_F(SimulateCli, DegradedAndFailedRunsExitNonZero) {
  const auto lagging = run("simulate " + scenario("delays-ignored") + " --out " + out_.string());
  EXPECT_EQ(lagging.status, 3) << lagging.err;
  EXPECT_THAT(lagging.out, HasSubstr("delays-ignored: degraded (the synchronisation error reached 14.52 mm"));
  EXPECT_EQ(nlohmann::json::parse(slurp(out_ / "summary.json"))["status"], "degraded");
  const auto off_plan = run("simulate " + scenario("thesis-cell-100") +
                            " --quiet --set motion_controller.scale_error_pct=5 --out " + (out_ / "failed").string());
  EXPECT_EQ(off_plan.status, 4) << off_plan.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(out_ / "failed" / "summary.json"))["status"], "failed");
}

TEST_F(SimulateCli, BadScenarioStopsBeforeAnythingIsWritten) {
  const auto bad = dir_ / "bad.toml";
  std::string text = slurp(scenario("thesis-cell-100"));
  text.replace(text.find("robot_speed_mm_s = 200.0"), 24, "robot_speed_mm_s = -3");
  std::ofstream(bad) << text;
  const auto r = run("simulate " + bad.string() + " --out " + out_.string());
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr(bad.string() + ":"));
  EXPECT_THAT(r.err, HasSubstr("path.robot_speed_mm_s: expected a number (0, 5000] mm/s, got -3"));
  EXPECT_FALSE(fs::exists(out_));
}

// Issue 15: the output directory is checked before the run, and holds one run's complete files.
TEST_F(SimulateCli, AnUnusableOutputDirectoryIsNamedBeforeTheRun) {
  std::ofstream(dir_ / "afile") << "x";
  const auto under_a_file =
      run("simulate " + scenario("thesis-cell-100") + " --out " + (dir_ / "afile" / "out").string());
  EXPECT_EQ(under_a_file.status, 1);
  EXPECT_THAT(under_a_file.err,
              HasSubstr("error: cannot write the run's files to " + (dir_ / "afile" / "out").string() +
                        ": cannot create " + (dir_ / "afile").string()));
  EXPECT_EQ(under_a_file.out, "");  // nothing was run: no outcome printed
  const auto a_file = run("simulate " + scenario("thesis-cell-100") + " --out " + (dir_ / "afile").string());
  EXPECT_EQ(a_file.status, 1);
  EXPECT_THAT(a_file.err, HasSubstr((dir_ / "afile").string() + ": it exists and is not a directory"));
  // A directory with other files is not replaced, and keeps them.
  fs::create_directories(dir_ / "notes");
  std::ofstream(dir_ / "notes" / "notes.txt") << "mine";
  const auto foreign = run("simulate " + scenario("thesis-cell-100") + " --out " + (dir_ / "notes").string());
  EXPECT_EQ(foreign.status, 1);
  EXPECT_THAT(foreign.err, HasSubstr("it holds notes.txt, which is not a run's file"));
  EXPECT_EQ(slurp(dir_ / "notes" / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(dir_ / "notes" / "summary.json"));
}

TEST_F(SimulateCli, ARerunReplacesThePreviousRunWhole) {
  ASSERT_EQ(run("simulate " + scenario("thesis-cell-100") + " --quiet --out " + out_.string()).status, 0);
  ASSERT_TRUE(fs::exists(out_ / "report.html"));
  // Without a report this time: the previous run's report does not stay beside the new summary.
  const auto again = run("simulate " + scenario("thesis-cell-150") + " --quiet --set output.html_report=false --out " +
                         out_.string() + "/");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_FALSE(fs::exists(out_ / "report.html"));
  EXPECT_EQ(nlohmann::json::parse(slurp(out_ / "summary.json"))["scenario"], "thesis-cell-150");
  // Nothing is left beside it: the files were written in a sibling that became the directory.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_.path())) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"out"});
}

TEST_F(SimulateCli, BadOverrideNamesTheOverride) {
  const auto r = run("simulate " + scenario("thesis-cell-100") + " --set conveyor.sped_mm_s=1 --out " + out_.string());
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("--set conveyor.sped_mm_s: unknown key"));
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(SimulateCli, ABeltThatReversesUnderTheRobotAbortsTheRun) {
  const auto r = run("simulate " + scenario("thesis-cell-100") +
                     " --quiet --set conveyor.profile=steps --set 'conveyor.steps=[{time_s = 6, speed_mm_s = -100}]'"
                     " --out " +
                     out_.string());
  EXPECT_EQ(r.status, 6) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "aborted");
  EXPECT_THAT(summary["reason"].get<std::string>(), HasSubstr("the belt ran backwards"));
}

TEST_F(SimulateCli, AnyPathLetsAScenarioNameARobotFileOutsideItsFolder) {
  fs::create_directories(dir_ / "elsewhere");
  fs::copy_file(fs::path(workcell::test::source_dir()) / "robots" / "puma560.toml", dir_ / "elsewhere" / "arm.toml");
  const auto args = "simulate " + scenario("thesis-cell-100") +
                    " --quiet --set robot.model=" + (dir_ / "elsewhere" / "arm.toml").string() + " --out " +
                    out_.string();
  const auto refused = run(args);
  EXPECT_EQ(refused.status, 2);
  EXPECT_THAT(refused.err, HasSubstr("--set robot.model: \"" + (dir_ / "elsewhere" / "arm.toml").string() + "\" is "));
  EXPECT_THAT(refused.err, HasSubstr("workcell --any-path allows it"));
  EXPECT_FALSE(fs::exists(out_));
  const auto allowed = run("--any-path " + args);
  EXPECT_EQ(allowed.status, 0) << allowed.err;
  EXPECT_TRUE(fs::exists(out_ / "summary.json"));
}

TEST_F(SimulateCli, MissingScenarioFile) {
  const auto r = run("simulate /nonexistent.toml --out " + out_.string());
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent.toml: no such file"));
}

}  // namespace
