#include "workcell/sim/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>

#include "support/paths.hpp"
#include "test_scenarios.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/line/line_scenario.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell::sim;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), {}};
}

const std::string& thesis_text() {
  static const std::string text = read(test_support::scenario_path("thesis-cell-100"));
  return text;
}

// 1-based line of the first occurrence of `needle` in the thesis scenario.
int line_of(const std::string& needle) {
  const auto pos = thesis_text().find(needle);
  return 1 + static_cast<int>(std::count(thesis_text().begin(), thesis_text().begin() + static_cast<long>(pos), '\n'));
}

std::string at(const std::string& needle, int line_offset = 0) {
  return "edited.toml:" + std::to_string(line_of(needle) + line_offset) + ": ";
}

// The error text for the thesis scenario edited by a regex replacement, or "" if valid.
std::string error_after(const std::string& pattern, const std::string& replacement) {
  const std::string text =
      std::regex_replace(thesis_text(), std::regex(pattern), replacement, std::regex_constants::format_first_only);
  try {
    parse_scenario(text, "edited.toml");
    return {};
  } catch (const workcell::config::Error& e) {
    return e.what();
  }
}

TEST(Scenario, EveryShippedScenarioLoads) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(workcell::test::source_dir() + "/scenarios")) {
    // A line scenario is line/'s (tests/line).
    if (f.path().extension() != ".toml" || workcell::line::is_line_scenario(f.path())) continue;
    EXPECT_NO_THROW(load_scenario(f.path())) << f.path();
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(Scenario, ThesisCellValues) {
  const auto s = load_scenario(test_support::scenario_path("thesis-cell-100"));
  EXPECT_DOUBLE_EQ(s.controller.cycle.home.x(), 0.21);
  EXPECT_DOUBLE_EQ(s.plant.camera.station_x, -0.79);
  EXPECT_DOUBLE_EQ(s.controller.cycle.envelope.upstream_limit, -0.62);
  EXPECT_DOUBLE_EQ(s.controller.cycle.envelope.downstream_limit, 0.61);
  EXPECT_DOUBLE_EQ(s.controller.path.settings.robot_speed, 0.2);
  EXPECT_DOUBLE_EQ(s.plant.conveyor.nominal_speed, 0.1);
  EXPECT_NEAR(s.controller.timing.total_delay, 0.0961, 1e-12);
}

TEST(Scenario, UnknownKey) {
  EXPECT_THAT(error_after("speed_mm_s = 100.0", "speed_mm_s = 100.0\nsped_mm_s = 1"),
              HasSubstr(at("speed_mm_s = 100.0", 1) + "conveyor.sped_mm_s: unknown key"));
}

TEST(Scenario, MissingRequiredKey) {
  EXPECT_THAT(error_after("speed_mm_s = 100.0\n", ""), HasSubstr(at("[conveyor]") + "conveyor.speed_mm_s: missing"));
}

TEST(Scenario, WrongType) {
  EXPECT_THAT(error_after("robot_speed_mm_s = 200.0", "robot_speed_mm_s = \"fast\""),
              HasSubstr(at("robot_speed_mm_s") + "path.robot_speed_mm_s: expected a number"));
}

TEST(Scenario, OutOfRange) {
  EXPECT_THAT(error_after("speed_mm_s = 100.0", "speed_mm_s = -5"),
              HasSubstr(at("speed_mm_s = 100.0") + "conveyor.speed_mm_s: expected a number [0, 2000] mm/s, got -5"));
}

TEST(Scenario, JerkLimitedLimitsArePositiveAndFinite) {
  const std::string model = "model = \"minimum-time\"";
  const auto with = [&](const std::string& keys) { return error_after(model, "model = \"jerk-limited\"\n" + keys); };
  EXPECT_EQ(with("acceleration_mm_s2 = 500.0\njerk_mm_s3 = 5000.0"), "");
  EXPECT_THAT(with("jerk_mm_s3 = 0.0"),
              HasSubstr(at(model, 1) + "path.jerk_mm_s3: expected a number (0, 100000000] mm/s³, got 0"));
  EXPECT_THAT(with("acceleration_mm_s2 = -1.0"),
              HasSubstr(at(model, 1) + "path.acceleration_mm_s2: expected a number (0, 1000000] mm/s², got -1"));
  EXPECT_THAT(with("acceleration_mm_s2 = inf"), HasSubstr(at(model, 1) + "path.acceleration_mm_s2: expected a number"));
  EXPECT_THAT(with("jerk_mm_s3 = nan"), HasSubstr(at(model, 1) + "path.jerk_mm_s3: expected a number"));
  // Only the jerk-limited model reads them.
  EXPECT_THAT(error_after(model, model + "\njerk_mm_s3 = 5000.0"),
              HasSubstr(at(model, 1) + "path.jerk_mm_s3: unknown key"));
}

TEST(Scenario, InconsistentTotalDelay) {
  EXPECT_THAT(error_after("total_delay_ms = 96.1", "total_delay_ms = 90.0"),
              HasSubstr("controller.total_delay_ms: must equal sample_period_ms + preparatory_delay_ms = 96.10 ms"));
}

TEST(Scenario, HomeOutsideEnvelope) {
  EXPECT_THAT(error_after("home_mm = \\[210.0", "home_mm = [710.0"), HasSubstr("robot.home_mm: home x = 710.0 mm"));
}

TEST(Scenario, PlantDelayShorterThanSamplePeriod) {
  EXPECT_THAT(error_after("preparatory_delay_ms = 70.0", "preparatory_delay_ms = 10.0"),
              HasSubstr("motion_controller.preparatory_delay_ms: must be at least the sample period"));
}

TEST(Scenario, OverridesUseTheScenarioKeys) {
  const auto s =
      load_scenario(test_support::scenario_path("thesis-cell-100"), {"conveyor.speed_mm_s=150", "path.delays=ignored"});
  EXPECT_DOUBLE_EQ(s.plant.conveyor.nominal_speed, 0.15);
  EXPECT_EQ(s.controller.path.delays, workcell::control::PathConfig::Delays::ignored);
  EXPECT_EQ(s.controller.model_timing().total_delay, 0.0);
  try {
    load_scenario(test_support::scenario_path("thesis-cell-100"), {"conveyor.speed_mm_s=fast"});
    FAIL() << "accepted a string speed";
  } catch (const workcell::config::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set conveyor.speed_mm_s: expected a number"));
  }
}

TEST(Scenario, TheApproachAccelerationIsPositive) {
  const std::string line = "robot_speed_mm_s = 200.0";
  EXPECT_EQ(error_after(line, line + "\napproach_acceleration_mm_s2 = 1000"), "");
  EXPECT_THAT(error_after(line, line + "\napproach_acceleration_mm_s2 = 0"),
              HasSubstr(at(line, 1) + "path.approach_acceleration_mm_s2: expected a number"));
}

TEST(Scenario, TheSmithPredictorsModelIsCheckedAtItsKey) {
  auto with_predictor = [](const std::string& delay, const std::string& a) {
    return error_after("\\[output\\]", "[feedback]\nkc = 0.2\nti_s = 0.06\n[feedback.predictor]\ndelay_samples = " +
                                           delay + "\nb = [0.5, 0.5]\na = [" + a + "]\n\n[output]");
  };
  EXPECT_EQ(with_predictor("4", "-0.5"), "");
  EXPECT_THAT(with_predictor("4", "-1.0"),
              HasSubstr(at("[output]", 6) + "feedback.predictor.a: A(z) has a pole on or outside the unit circle"));
  EXPECT_THAT(with_predictor("0", "-0.5"), HasSubstr(at("[output]", 4) + "feedback.predictor.delay_samples"));
  EXPECT_THAT(with_predictor("15", "-0.5"),
              HasSubstr("feedback.predictor.b: the delay plus the number of b's must not exceed 16"));
}

TEST(Scenario, TheManoeuvreHoldIsReadAndCheckedAtItsKeys) {
  auto with_hold = [](const std::string& hold, const std::string& step) {
    return error_after("\\[output\\]", "[feedback]\nkc = 0.2\nti_s = 0.06\nmanoeuvre_hold_ms = " + hold +
                                           "\nmanoeuvre_speed_step_mm_s = " + step + "\n\n[output]");
  };
  EXPECT_EQ(with_hold("130", "10"), "");
  const auto s = parse_scenario(
      std::regex_replace(thesis_text(), std::regex("\\[output\\]"),
                         "[feedback]\nmanoeuvre_hold_ms = 130\nmanoeuvre_speed_step_mm_s = 20\n\n[output]",
                         std::regex_constants::format_first_only),
      "edited.toml");
  ASSERT_TRUE(s.controller.feedback);
  EXPECT_DOUBLE_EQ(s.controller.feedback->manoeuvre_hold, 0.130);
  EXPECT_DOUBLE_EQ(s.controller.feedback->manoeuvre_speed_step, 0.020);
  EXPECT_THAT(with_hold("-1", "10"), HasSubstr(at("[output]", 3) + "feedback.manoeuvre_hold_ms"));
  EXPECT_THAT(with_hold("2000", "10"), HasSubstr(at("[output]", 3) + "feedback.manoeuvre_hold_ms"));
  EXPECT_THAT(with_hold("130", "0"), HasSubstr(at("[output]", 4) + "feedback.manoeuvre_speed_step_mm_s"));
}

TEST(Scenario, TheBeltEstimatorIsAChoiceAndTheKalmanFilterTracesItsInnovation) {
  const auto path = test_support::scenario_path("thesis-cell-feedback");
  try {
    load_scenario(path, {"controller.belt_estimator=median"});
    FAIL() << "accepted an unknown estimator";
  } catch (const workcell::config::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set controller.belt_estimator"));
    EXPECT_THAT(e.what(), HasSubstr("kalman"));
  }
  const auto s = load_scenario(path, {"controller.belt_estimator=kalman", "controller.belt_speed_noise_mm_s=5"});
  EXPECT_EQ(s.controller.cycle.belt.method, workcell::control::BeltEstimatorConfig::Method::kalman);
  EXPECT_DOUBLE_EQ(s.controller.cycle.belt.speed_noise, 0.005);
  EXPECT_EQ(s.controller.cycle.belt.regulation, 0.0);  // no regulation model unless the drive's spec is given
  const auto drive = load_scenario(path, {"controller.belt_estimator=kalman", "controller.belt_regulation_percent=1",
                                          "controller.belt_regulation_time_constant_s=0.4"});
  EXPECT_DOUBLE_EQ(drive.controller.cycle.belt.regulation, 0.01);
  EXPECT_DOUBLE_EQ(drive.controller.cycle.belt.regulation_time_constant, 0.4);
  for (const char* bad : {"controller.belt_regulation_percent=-1", "controller.belt_regulation_time_constant_s=0"}) {
    try {
      load_scenario(path, {bad});
      FAIL() << "accepted " << bad;
    } catch (const workcell::config::Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("--set ") + std::string(bad).substr(0, std::string(bad).find('='))));
    }
  }
  const auto run = simulate(s);
  const auto& columns = run.trace.columns;
  const auto at = std::find(columns.begin(), columns.end(), "belt_innovation_mm");
  ASSERT_NE(at, columns.end());
  // On this 0.1 mm encoder the innovations stay within two counts once the filter has started
  // (measured: 0.13 mm at most).
  const auto i = static_cast<std::size_t>(at - columns.begin());
  double largest = 0;
  for (std::size_t r = 10; r < run.trace.rows.size(); ++r)
    largest = std::max(largest, std::abs(run.trace.rows[r].values[i]));
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(largest, 0.2);
  EXPECT_EQ(run.summary.status, "ok");
}

// Issue 15: values a real cell cannot have are refused at their key's line, with the range or
// the rule they break.
TEST(ScenarioPhysics, PortSlowerThanThePathIsRefused) {
  EXPECT_THAT(error_after("max_speed_mm_s = 1000.0", "max_speed_mm_s = 50"),
              HasSubstr(at("max_speed_mm_s = 1000.0") +
                        "motion_controller.max_speed_mm_s: must be at least path.robot_speed_mm_s (200 mm/s)"));
  EXPECT_THAT(error_after("robot_speed_mm_s = 200.0", "robot_speed_mm_s = 5000"),
              HasSubstr(at("max_speed_mm_s = 1000.0") +
                        "motion_controller.max_speed_mm_s: must be at least path.robot_speed_mm_s (5000 mm/s)"));
  EXPECT_THAT(error_after("return_speed_mm_s = 200.0", "return_speed_mm_s = 2000"),
              HasSubstr("motion_controller.max_speed_mm_s: must be at least robot.return_speed_mm_s (2000 mm/s)"));
  EXPECT_THAT(error_after("max_speed_mm_s = 1000.0", "max_speed_mm_s = 1e-300"),
              HasSubstr(at("max_speed_mm_s = 1000.0") +
                        "motion_controller.max_speed_mm_s: expected a number [1, 10000] mm/s, got 1e-300"));
  EXPECT_EQ(error_after("max_speed_mm_s = 1000.0", "max_speed_mm_s = 200"), "");  // the limit itself is allowed
}

TEST(ScenarioPhysics, PortLimitLeftAtItsDefaultIsNamed) {
  // Without the key, the default 1000 mm/s is blamed at its table's line.
  std::string text = std::regex_replace(thesis_text(), std::regex("max_speed_mm_s = 1000.0\n"), "");
  text = std::regex_replace(text, std::regex("robot_speed_mm_s = 200.0"), "robot_speed_mm_s = 4000");
  try {
    parse_scenario(text, "edited.toml");
    FAIL() << "accepted V_r = 4000 mm/s over a 1000 mm/s port";
  } catch (const workcell::config::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(at("[motion_controller]") +
                                    "motion_controller.max_speed_mm_s: must be at least path.robot_speed_mm_s "
                                    "(4000 mm/s): the robot's port would refuse the robot's own path, got 1000"));
  }
}

TEST(ScenarioPhysics, EncoderResolutionInRangeAndFinerThanAFrame) {
  EXPECT_THAT(error_after("resolution_mm = 0.1", "resolution_mm = 1e-20"),
              HasSubstr(at("resolution_mm = 0.1") +
                        "belt_encoder.resolution_mm: expected a number [0.0001, 10] mm, got 1e-20"));
  EXPECT_THAT(error_after("resolution_mm = 0.1", "resolution_mm = 8"),
              HasSubstr(at("resolution_mm = 0.1") +
                        "belt_encoder.resolution_mm: must be at most a tenth of camera.frame_length_mm (46 mm)"));
}

TEST(ScenarioPhysics, RippleCannotReverseTheBelt) {
  EXPECT_THAT(error_after("speed_mm_s = 100.0", "speed_mm_s = 100.0\nripple_amplitude_mm_s = 1e308"),
              HasSubstr(at("speed_mm_s = 100.0", 1) +
                        "conveyor.ripple_amplitude_mm_s: expected a number [0, 2000] mm/s, got 1e+308"));
  EXPECT_THAT(
      error_after("speed_mm_s = 100.0", "speed_mm_s = 100.0\nripple_amplitude_mm_s = 100"),
      HasSubstr(at("speed_mm_s = 100.0", 1) +
                "conveyor.ripple_amplitude_mm_s: must be less than the belt's slowest running speed, 100 mm/s"));
  // A stepped profile: its slowest running step counts.
  EXPECT_THAT(error_after("profile = \"constant\"",
                          "profile = \"steps\"\nripple_amplitude_mm_s = 30\nsteps = [{time_s = 1, speed_mm_s = 20}]"),
              HasSubstr("conveyor.ripple_amplitude_mm_s: must be less than the belt's slowest running speed, 20 mm/s"));
  EXPECT_EQ(error_after("speed_mm_s = 100.0", "speed_mm_s = 100.0\nripple_amplitude_mm_s = 99"), "");
}

TEST(ScenarioPhysics, FramesMustNotComeFasterThanTheCameraTransfersThem) {
  EXPECT_THAT(
      error_after("frame_length_mm = 46.0", "frame_length_mm = 1e-300"),
      HasSubstr(at("frame_length_mm = 46.0") + "camera.frame_length_mm: expected a number [1, 1000] mm, got 1e-300"));
  // 1 mm at 100 mm/s (+3 σ of the 1 % regulation) is 9.7 ms, less than t_it = 14 ms.
  EXPECT_THAT(error_after("frame_length_mm = 46.0", "frame_length_mm = 1.0"),
              HasSubstr(at("frame_length_mm = 46.0") +
                        "camera.frame_length_mm: the belt, at up to 103.0 mm/s, runs 1 mm in 9.71 ms, less than the "
                        "camera.transfer_overhead_ms = 14 ms"));
  EXPECT_THAT(error_after("transfer_overhead_ms = 14.0", "transfer_overhead_ms = 1e308"),
              HasSubstr("camera.transfer_overhead_ms: expected a number [0, 1000] ms"));
}

TEST(ScenarioPhysics, PartMustFitTheWindow) {
  EXPECT_THAT(error_after("width_mm = 60.0", "width_mm = 1e308"),
              HasSubstr(at("width_mm = 60.0") + "workpiece.width_mm: expected a number [1, 1000] mm, got 1e+308"));
  // Y_c = 30 mm: a 220 mm wide part reaches 140 mm, beyond the window's 132.5 mm.
  EXPECT_THAT(
      error_after("width_mm = 60.0", "width_mm = 220"),
      HasSubstr(at("width_mm = 60.0") + "workpiece.width_mm: the part, 220 mm wide at lateral_mm = 30, does not "
                                        "fit the camera window across the belt (-132.5 to 132.5 mm"));
  EXPECT_EQ(error_after("width_mm = 60.0", "width_mm = 205"), "");
}

TEST(ScenarioPhysics, AbsurdLengthIsBlamedOnLengthNotOnTheDefaultStart) {
  const auto error = error_after("length_mm = 100.0", "length_mm = 1e308");
  EXPECT_THAT(error,
              HasSubstr(at("length_mm = 100.0") + "workpiece.length_mm: expected a number [1, 1000] mm, got 1e+308"));
  EXPECT_THAT(error, Not(HasSubstr("start_x_mm")));
  EXPECT_EQ(error_after("length_mm = 100.0", "length_mm = 1000"), "");
}

TEST(ScenarioPhysics, TolerancesAreRead) {
  const auto s = load_scenario(test_support::scenario_path("thesis-cell-100"),
                               {"simulation.sync_tolerance_mm=0.5", "simulation.interception_tolerance_mm=3"});
  EXPECT_DOUBLE_EQ(s.simulation.sync_tolerance, 0.0005);
  EXPECT_DOUBLE_EQ(s.simulation.interception_tolerance, 0.003);
  const auto defaults = load_scenario(test_support::scenario_path("thesis-cell-100"));
  EXPECT_DOUBLE_EQ(defaults.simulation.sync_tolerance, 0.002);
  EXPECT_DOUBLE_EQ(defaults.simulation.interception_tolerance, 0.005);
  EXPECT_THROW(load_scenario(test_support::scenario_path("thesis-cell-100"), {"simulation.sync_tolerance_mm=0"}),
               workcell::config::Error);
}

TEST(Scenario, MissingFile) { EXPECT_THROW(load_scenario("/nonexistent/cell.toml"), workcell::config::Error); }

}  // namespace
