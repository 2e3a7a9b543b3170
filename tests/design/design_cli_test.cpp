// `workcell design` as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"
#include "support/paths.hpp"

using ::testing::HasSubstr;
using ::testing::Not;
using workcell::test::slurp;

namespace {

class DesignCli : public workcell::test::CliTest {
 protected:
  static std::string cell(const std::string& name) { return workcell::test::source_dir() + "/cells/" + name + ".toml"; }
};

}  // namespace

TEST_F(DesignCli, PrintsTheDesignOfThePapersExample) {
  const auto r = run("design " + cell("paper-example"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("intercept distance d_m"));
  EXPECT_THAT(r.out, HasSubstr("424.5 mm"));
  EXPECT_THAT(r.out, HasSubstr("under-sized"));
  EXPECT_THAT(r.out, HasSubstr("optimal distance D*"));
}

TEST_F(DesignCli, JsonHasTheRequiredKeys) {
  const auto r = run("design " + cell("over-sized") + " --json --spacing 3000");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"intercept_time_s", "intercept_distance_mm", "productive_time_s", "idle_time_s",
                        "optimal_distance_mm", "verdict"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["verdict"], "over-sized");
  EXPECT_GT(j["idle_time_s"].get<double>(), 0.0);
  EXPECT_NEAR(j["productive_time_s"].get<double>(), 1230.0 / 300.0, 1e-6);
  EXPECT_EQ(j["spacing_mm"], 3000.0);
  EXPECT_TRUE(j["cycle_rate"][0]["parts_per_minute"].is_number());
}

TEST_F(DesignCli, InfeasibleCellExitsWithTheRefusedStatusAndSaysWhy) {
  const auto r = run("design " + cell("slow-robot") + " --json");
  EXPECT_EQ(r.status, 5);  // no solution (docs/cli.md#exit-status)
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "infeasible");
  EXPECT_TRUE(j["intercept_time_s"].is_null());
  EXPECT_THAT(j["violated_condition"].get<std::string>(), HasSubstr("appendix D"));
}

TEST_F(DesignCli, SweepWritesTheReportWithTheFigures) {
  const auto r = run("design " + cell("thesis-cell") + " --sweep --out " + dir_.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto html = slurp(dir_ / "design.html");
  for (const char* s : {"Fig. 3", "Fig. 4", "Fig. 5", "Fig. 6", "camera-robot distance", "Cycle rate"})
    EXPECT_THAT(html, HasSubstr(s)) << s;
  EXPECT_THAT(html, HasSubstr("<svg"));
}

TEST_F(DesignCli, MalformedCellIsRejectedWithFileLineAndKey) {
  const auto bad = dir_ / "bad.toml";
  std::string text = slurp(cell("paper-example"));
  const auto at = text.find("robot_speed_mm_s = 600.0");
  text.replace(at, 24, "robot_speed_mm_s = \"fast\"");
  std::ofstream(bad) << text;
  const auto r = run("design " + bad.string());
  EXPECT_EQ(r.status, 2);
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  EXPECT_THAT(r.err, HasSubstr(bad.string() + ":" + std::to_string(line) + ": path.robot_speed_mm_s"));
}

TEST_F(DesignCli, AnAbsurdPartLengthIsRefusedNotAnsweredWithNan) {
  // Issue 15: length_mm = 1e308 printed -nan times, the verdict "over-sized" and exit 0.
  const auto bad = dir_ / "long.toml";
  std::string text = slurp(workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml");
  const auto at = text.find("length_mm = 100.0");
  text.replace(at, 17, "length_mm = 1e308");
  std::ofstream(bad) << text;
  const auto r = run("design " + bad.string());
  EXPECT_EQ(r.status, 2);
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  EXPECT_THAT(r.err, HasSubstr(bad.string() + ":" + std::to_string(line) +
                               ": workpiece.length_mm: expected a number [1, 1000] mm, got 1e+308"));
  EXPECT_THAT(r.out, Not(HasSubstr("nan")));
}

TEST_F(DesignCli, ASpacingThatIsNoDistanceIsRefused) {
  for (const char* spacing : {"nan", "0", "inf", "-5", "1e-300", "1e308", "far"}) {
    const auto r = run("design " + cell("paper-example") + " --spacing " + spacing);
    EXPECT_NE(r.status, 0) << spacing;
    EXPECT_THAT(r.err, HasSubstr(std::string("--spacing: expected a spacing in [1, 100000] mm, got ") + spacing));
    EXPECT_THAT(r.out, Not(HasSubstr("parts/min")));
  }
  const auto ok = run("design " + cell("paper-example") + " --spacing 3000");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("at 3000 mm:"));
}

TEST_F(DesignCli, AScenarioAndItsCellFileHaveTheSameDesign) {
  const auto scenario = run("design " + workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml --json");
  const auto file = run("design " + cell("thesis-cell") + " --json");
  ASSERT_EQ(scenario.status, 0) << scenario.err;
  ASSERT_EQ(file.status, 0) << file.err;
  auto from_scenario = nlohmann::json::parse(scenario.out), from_file = nlohmann::json::parse(file.out);
  EXPECT_EQ(from_scenario["name"], "thesis-cell-100");
  from_scenario.erase("name");
  from_file.erase("name");
  EXPECT_EQ(from_scenario, from_file);
}
