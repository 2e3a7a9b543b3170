// Cell files: the shipped examples, what they mean, and malformed ones rejected with file, line, key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "support/paths.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/design/cell.hpp"
#include "workcell/design/report.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/line/line_scenario.hpp"
#include "workcell/sim/scenario.hpp"

using namespace workcell;
using design::Cell;
using ::testing::HasSubstr;

namespace {

std::string cell_path(const std::string& name) { return workcell::test::source_dir() + "/cells/" + name + ".toml"; }

const char* const minimal = R"(
[conveyor]
speed_mm_s = 300.0
[camera]
station_x_mm = -790.0
[vision]
processing_ms_per_frame = 430.0
[workpiece]
frames = 2
lateral_mm = 165.0
height_mm = -100.0
[robot]
home_mm = [210.0, 300.0, -100.0]
[path]
robot_speed_mm_s = 600.0
[envelope]
upstream_limit_mm = -620.0
downstream_limit_mm = 610.0
)";

// The issues a malformed document raises.
std::vector<config::Issue> issues_of(const std::string& text) {
  try {
    design::parse_cell(text, "bad.toml");
  } catch (const config::Error& e) {
    return e.issues();
  }
  return {};
}

int line_of(const std::string& text, const std::string& what) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(text.find(what)), '\n'));
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

std::vector<std::filesystem::path> scenario_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(workcell::test::source_dir() + "/scenarios"))
    if (e.path().extension() == ".toml" && !workcell::line::is_line_scenario(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Every quantity of two cells, name and source aside (to rounding: readers may scale by the unit differently).
void expect_same_cell(const Cell& a, const Cell& b) {
  EXPECT_DOUBLE_EQ(a.belt_speed, b.belt_speed);
  EXPECT_DOUBLE_EQ(a.camera_x, b.camera_x);
  EXPECT_NEAR(a.part_offset, b.part_offset, 1e-15);
  EXPECT_EQ(a.vision.frames, b.vision.frames);
  EXPECT_DOUBLE_EQ(a.vision.frame_length, b.vision.frame_length);
  EXPECT_DOUBLE_EQ(a.vision.transfer_time, b.vision.transfer_time);
  EXPECT_DOUBLE_EQ(a.vision.analysis_time_per_frame, b.vision.analysis_time_per_frame);
  EXPECT_DOUBLE_EQ(a.vision.matching_time, b.vision.matching_time);
  EXPECT_NEAR((a.home - b.home).norm(), 0.0, 1e-15);
  EXPECT_NEAR(a.target_y, b.target_y, 1e-15);
  EXPECT_NEAR(a.target_z, b.target_z, 1e-15);
  EXPECT_DOUBLE_EQ(a.approach_height, b.approach_height);
  EXPECT_DOUBLE_EQ(a.approach_speed, b.approach_speed);
  EXPECT_DOUBLE_EQ(a.robot_speed, b.robot_speed);
  EXPECT_DOUBLE_EQ(a.return_speed, b.return_speed);
  EXPECT_DOUBLE_EQ(a.return_acceleration, b.return_acceleration);
  EXPECT_DOUBLE_EQ(a.upstream_limit, b.upstream_limit);
  EXPECT_DOUBLE_EQ(a.downstream_limit, b.downstream_limit);
  EXPECT_EQ(a.scheme, b.scheme);
  EXPECT_NEAR(a.waiting_position().x(), b.waiting_position().x(), 1e-12);
  EXPECT_DOUBLE_EQ(a.controller.sample_period, b.controller.sample_period);
  EXPECT_DOUBLE_EQ(a.controller.preparatory_delay, b.controller.preparatory_delay);
  EXPECT_DOUBLE_EQ(a.controller.detection_phase, b.controller.detection_phase);
  EXPECT_DOUBLE_EQ(a.optimal_tolerance, b.optimal_tolerance);
}

}  // namespace

TEST(CellFile, ReadsThePaperExample) {
  const Cell c = design::load_cell(cell_path("paper-example"));
  EXPECT_EQ(c.name, "paper-example");
  EXPECT_DOUBLE_EQ(c.belt_speed, 0.3);
  EXPECT_NEAR(c.distance(), 1.0, 1e-12);
  EXPECT_NEAR(c.upstream_limit - c.camera_x, 0.17, 1e-12);   // L1
  EXPECT_NEAR(c.downstream_limit - c.camera_x, 1.4, 1e-12);  // L1 + L0
  EXPECT_NEAR(c.home.y() - c.target_y, 0.135, 1e-12);        // y_om
  EXPECT_NEAR(c.home.z() - c.target_z, 0.0, 1e-12);          // z_om
  EXPECT_NEAR(design::analysis_time(c.vision, c.belt_speed), 0.43, 1e-12);
  EXPECT_EQ(c.part_offset, 0.0);
  EXPECT_EQ(c.scheme, design::Scheme::home);
  EXPECT_EQ(c.controller.sample_period, 0.0);  // design.controller_delays = false
  EXPECT_EQ(c.controller.preparatory_delay, 0.0);
}

TEST(CellFile, AllShippedCellsLoad) {
  for (const char* name : {"paper-example", "thesis-cell", "over-sized", "slow-robot"})
    EXPECT_NO_THROW(design::load_cell(cell_path(name))) << name;
}

TEST(CellFile, EveryScenarioIsACellFileOfTheCellItSimulates) {
  const auto files = scenario_files();
  ASSERT_GE(files.size(), 10u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    Cell read, from_scenario;
    ASSERT_NO_THROW(read = design::load_cell(file));
    from_scenario = design::cell_from_scenario(sim::load_scenario(file));
    EXPECT_EQ(read.name, from_scenario.name);
    EXPECT_EQ(read.source, from_scenario.source);
    expect_same_cell(read, from_scenario);
  }
}

TEST(CellFile, ThesisCellIsTheSimulatorsThesisCell) {
  const Cell file = design::load_cell(cell_path("thesis-cell"));
  const Cell scenario = design::load_cell(workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml");
  expect_same_cell(file, scenario);
  EXPECT_EQ(file.vision.frames, 3);
  EXPECT_NEAR(file.target_y, 0.5, 1e-12);                        // centreline 470 mm + 30 mm
  EXPECT_NEAR(file.target_z, -0.2, 1e-12);                       // surface −300 mm + 100 mm
  EXPECT_NEAR(file.controller.preparatory_delay, 0.070, 1e-12);  // the motion controller's real τd
  // The design of both, every number of the report.
  auto report_of = [](const Cell& c) {
    auto j = design::to_json(design::make_report(c, 1500 * units::mm));
    j.erase("name");
    return j;
  };
  EXPECT_EQ(report_of(file), report_of(scenario));
}

TEST(CellFile, KeysLeftOutMeanWhatTheyMeanToTheSimulator) {
  const std::string required_only = R"(
[conveyor]
speed_mm_s = 100.0
[camera]
station_x_mm = -790.0
[workpiece]
lateral_mm = 30.0
height_mm = 100.0
[robot]
home_mm = [210.0, 420.0, -50.0]
[path]
model = "minimum-time"
robot_speed_mm_s = 200.0
[envelope]
upstream_limit_mm = -620.0
downstream_limit_mm = 610.0
)";
  const Cell c = design::parse_cell(required_only, "defaults.toml");
  expect_same_cell(c, design::cell_from_scenario(sim::parse_scenario(required_only, "defaults.toml")));
  EXPECT_EQ(c.vision.frames, 3);  // a 100 mm part, 46 mm frames
  EXPECT_NEAR(c.part_offset, 0.018 - 0.05, 1e-15);
  EXPECT_NEAR(c.vision.transfer_time, 0.014, 1e-15);
  EXPECT_NEAR(c.controller.sample_period, 0.0288, 1e-15);
}

TEST(CellFile, TheMotionControllersDelayIsTheRobots) {
  const Cell c = design::parse_cell(std::string(minimal) +
                                        "[controller]\nsample_period_ms = 20.0\npreparatory_delay_ms = 60.0\n"
                                        "detection_phase_ms = 5.0\n[motion_controller]\npreparatory_delay_ms = 65.0\n",
                                    "delays.toml");
  EXPECT_NEAR(c.controller.sample_period, 0.020, 1e-15);
  EXPECT_NEAR(c.controller.preparatory_delay, 0.065, 1e-15);
  EXPECT_NEAR(c.controller.detection_phase, 0.005, 1e-15);
  const Cell paper = design::parse_cell(std::string(minimal) + "[design]\ncontroller_delays = false\n", "paper.toml");
  EXPECT_EQ(paper.controller.sample_period, 0.0);
  EXPECT_EQ(paper.controller.preparatory_delay, 0.0);
}

TEST(CellFile, UnknownKeyInAScenarioIsRefusedWithFileLineAndKey) {
  const std::string scenario = slurp(workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml");
  for (const auto& [after, typo, key] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"seed = 1\n", "sede = 1\n", "conveyor.sede"},                // a run setting's table
           {"[output]\n", "directori = \"out\"\n", "output.directori"},  // a table only the run has
           {"settling_time_s = 0.5\n", "[vision.camera]\nmodle = 1\n", "vision.camera.modle"},  // checked settings
           {"[path]\n", "robot_sped_mm_s = 1.0\n", "path.robot_sped_mm_s"}}) {
    std::string text = scenario;
    text.insert(text.find(after) + after.size(), typo);
    const auto issues = issues_of(text);
    ASSERT_EQ(issues.size(), 1u) << key;
    EXPECT_EQ(issues[0].source, "bad.toml");
    EXPECT_EQ(issues[0].key, key);
    EXPECT_EQ(issues[0].line, line_of(text, typo) + (typo.starts_with("[") ? 1 : 0));
    EXPECT_THAT(issues[0].message, HasSubstr("unknown key"));
  }
}

TEST(CellFile, IssuesComeInLineOrder) {
  std::string text = minimal;
  text.replace(text.find("speed_mm_s = 300.0"), 18, "speed_mm_s = -1.0");
  text.replace(text.find("robot_speed_mm_s = 600.0"), 24, "robot_speed_mm_s = 0.0");
  text.insert(text.find("[camera]"), "typo = 1\n");
  text += "[supervisor]\nscheme = 7\n";
  const auto issues = issues_of(text);
  ASSERT_EQ(issues.size(), 4u);
  std::vector<std::string> keys;
  for (const auto& i : issues) keys.push_back(i.key);
  EXPECT_THAT(keys, ::testing::ElementsAre("conveyor.speed_mm_s", "conveyor.typo", "path.robot_speed_mm_s",
                                           "supervisor.scheme"));
}

TEST(CellFile, AnalysisTimeIsThePapersLinearModelWhenAnalysisIsTheBottleneck) {
  design::VisionTiming v;
  v.analysis_time_per_frame = 0.43;
  for (int n = 1; n <= 5; ++n) {
    v.frames = n;
    EXPECT_NEAR(design::analysis_time(v, 0.3), 0.43 * n, 1e-12);  // t_im = T_p1·N_f
  }
  // With a fast analysis the belt sets the pace: the last frame is taken (N−1)·l_f/V_c in.
  v = {5, 0.046, 0.014, 0.0293, 0.015};
  EXPECT_NEAR(design::analysis_time(v, 0.1), 4 * 0.46 + 0.014 + 0.0293 + 0.015, 1e-12);
}

TEST(CellFile, WaitingPositionsOfSchemesTwoAndThree) {
  Cell c = design::parse_cell(std::string(minimal) + "[supervisor]\nscheme = 2\nwaiting_fraction = 0.5\n", "w.toml");
  EXPECT_NEAR(c.waiting_position().x(), -0.79 + 0.5, 1e-12);
  EXPECT_NEAR(design::with_distance(c, 1.2).waiting_position().x(), 0.21 - 1.2 + 0.6, 1e-12);  // d/D follows D
  c = design::parse_cell(std::string(minimal) + "[supervisor]\nscheme = 3\n", "w.toml");
  EXPECT_NEAR(c.waiting_position().x(), -0.62, 1e-12);
  EXPECT_NEAR(c.rest_position().x(), -0.62, 1e-12);
}

TEST(CellFile, RejectsAnOutOfRangeValueWithFileLineAndKey) {
  std::string text = minimal;
  text.replace(text.find("robot_speed_mm_s = 600.0"), 24, "robot_speed_mm_s = -5.0");
  const auto issues = issues_of(text);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].source, "bad.toml");
  EXPECT_EQ(issues[0].key, "path.robot_speed_mm_s");
  EXPECT_EQ(issues[0].line, line_of(text, "robot_speed_mm_s"));
}

TEST(CellFile, ReportsEveryProblemAtOnce) {
  std::string text = minimal;
  text.replace(text.find("frames = 2"), 10, "frames = 2\nlength_mm = 90.0");
  text.replace(text.find("upstream_limit_mm = -620.0"), 26, "upstream_limit_mm = 700.0");
  text += "[robot_typo]\nspeed_mm_s = 1\n";
  const auto issues = issues_of(text);
  std::vector<std::string> keys;
  for (const auto& i : issues) {
    keys.push_back(i.key);
    EXPECT_GT(i.line, 0) << i.to_string();
  }
  EXPECT_THAT(keys, ::testing::IsSupersetOf(
                        {"workpiece.frames", "envelope.downstream_limit_mm", "robot.home_mm", "robot_typo"}));
}

TEST(CellFile, TheCameraSizesTheLibraryPart) {
  std::string text = minimal;
  text.replace(text.find("[vision]\n"), 9, "[vision]\nsource = \"camera\"\n");
  const auto issues = issues_of(text);
  std::vector<std::string> keys;
  for (const auto& i : issues) keys.push_back(i.key);
  EXPECT_THAT(keys, ::testing::ElementsAre("workpiece.part", "workpiece.frames"));  // the table's line, then the key's
  text.replace(text.find("frames = 2\n"), 11, "part = \"l-bracket\"\n");
  const Cell c = design::parse_cell(text, "camera.toml");
  EXPECT_GE(c.vision.frames, 2);
}

TEST(CellFile, RejectsAWaitingPositionOutsideTheEnvelope) {
  const auto issues = issues_of(std::string(minimal) + "[supervisor]\nscheme = 2\nwaiting_x_mm = -700.0\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "supervisor.waiting_x_mm");
  EXPECT_THAT(issues[0].message, HasSubstr("outside the working envelope"));
}

TEST(CellFile, RejectsATomlSyntaxErrorWithItsLine) {
  std::string text = minimal;
  text.replace(text.find("speed_mm_s = 300.0"), 18, "speed_mm_s = = 300");
  const auto issues = issues_of(text);
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].source, "bad.toml");
  EXPECT_EQ(issues[0].line, 3);
}
