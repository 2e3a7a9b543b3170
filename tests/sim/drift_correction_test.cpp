// A part drifting on the belt during synchronisation, measured by the wrist camera and corrected
// (appendix I.5) in the moving cell; the scenario keys of the drift and the wrist camera.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "test_scenarios.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/sim/plant.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell::sim;
using ::testing::HasSubstr;
using workcell::sim::test_support::scenario_path;

namespace {

// |effector − part| in the belt's plane at the last synchronisation sample, mm.
double final_error_mm(const RunResult& run) {
  const auto& t = run.trace;
  const auto ex = t.column("effector_x_mm"), ey = t.column("effector_y_mm");
  const auto px = t.column("workpiece_x_mm"), py = t.column("workpiece_y_mm");
  double e = NAN;
  for (const auto& r : t.rows)
    if (std::string_view(r.phase) == "synchronise")
      e = std::hypot(r.values[ex] - r.values[px], r.values[ey] - r.values[py]);
  return e;
}

// The arm's true tool rotation less the part's true orientation at the last synchronisation sample, deg.
double final_rotation_error_deg(const RunResult& run) {
  const auto& t = run.trace;
  const auto effector = t.column("effector_rotation_deg"), part = t.column("workpiece_theta_deg");
  double e = NAN;
  for (const auto& r : t.rows)
    if (std::string_view(r.phase) == "synchronise") e = r.values[effector] - r.values[part];
  return e;
}

RunResult run_drifting(bool correct) {
  return simulate(load_scenario(scenario_path("drifting-part"),
                                {std::string("wrist_camera.correct=") + (correct ? "true" : "false")}));
}

TEST(DriftCorrection, TheWristCameraCutsTheFinalErrorOfADriftingPartAtLeastThreefold) {
  // The thesis cell with all its errors, the part knocked (4, −3) mm and 3° at 7 s and creeping 2 mm
  // more by 8 s, while the robot follows it.
  const auto with = run_drifting(true);
  const auto without = run_drifting(false);
  const double e_with = final_error_mm(with), e_without = final_error_mm(without);
  EXPECT_GT(e_without, 5.0);  // the drift, (6, −3) mm, less the cell's own error
  EXPECT_LT(e_with * 3, e_without) << e_with << " mm with the correction, " << e_without << " mm without";
  // Both measured the same drift; only one fed it to the path task.
  ASSERT_TRUE(with.summary.drift && with.summary.drift->estimate);
  const auto& e = *with.summary.drift->estimate;
  ASSERT_TRUE(e.ok()) << workcell::vision::describe(e.refusal);
  EXPECT_NEAR(e.translation_mm.x(), 6.0, 0.5);
  EXPECT_NEAR(e.translation_mm.y(), -3.0, 0.5);
  EXPECT_NEAR(e.rotation_rad * 180 / 3.14159265358979323846, 3.0, 0.3);
  ASSERT_TRUE(without.summary.drift && without.summary.drift->estimate);
  EXPECT_NEAR(without.summary.drift->estimate->translation_mm.x(), e.translation_mm.x(), 1e-9);
}

TEST(DriftCorrection, TheEffectorTurnsWithThePartAndTheCorrectionCutsTheRotationErrorAtLeastThreefold) {
  // The same runs. The effector turns to the primary image's θ (20.03°) during the interception and
  // by the measured Δθ (2.95°) after the frame; the part is at 23°. At the last synchronisation sample
  // the PUMA's true tool rotation is 0.027° off the part's with the correction, 2.973° without.
  const auto with = run_drifting(true);
  const auto without = run_drifting(false);
  const double r_with = final_rotation_error_deg(with), r_without = final_rotation_error_deg(without);
  EXPECT_GT(std::abs(r_without), 2.5);  // the 3° knock, less the primary image's error
  EXPECT_LT(std::abs(r_with) * 3, std::abs(r_without))
      << r_with << " deg with the correction, " << r_without << " deg without";
  // Every command within the wrist's limits (the path task's 90°/s), and none clipped or refused.
  const auto& s = with.scenario;
  const double per_sample = s.controller.cycle.rotation_speed * s.controller.timing.sample_period;
  EXPECT_LE(per_sample, s.plant.motion_controller.max_rotation_speed * s.controller.timing.sample_period);
  const auto command = with.trace.column("command_rotation_deg");
  for (std::size_t i = 1; i < with.trace.rows.size(); ++i) {
    const double now = with.trace.rows[i].values[command], before = with.trace.rows[i - 1].values[command];
    ASSERT_TRUE(std::isfinite(now));
    EXPECT_LE(std::abs(now - before) * 3.14159265358979323846 / 180, per_sample + 1e-9) << i;
  }
  EXPECT_EQ(with.summary.clipped_samples, 0);
  EXPECT_EQ(with.summary.status, without.summary.status);
  // Back home unturned.
  EXPECT_NEAR(with.trace.rows.back().values[with.trace.column("effector_rotation_deg")], 0.0, 1e-6);
}

TEST(DriftCorrection, WithoutOrientingTheEffectorTheTraceHasNoRotationColumns) {
  const auto run = simulate(load_scenario(scenario_path("thesis-cell-camera")));
  EXPECT_THROW(run.trace.column("effector_rotation_deg"), std::out_of_range);
}

TEST(DriftCorrection, InAnIdealCellTheCorrectionLeavesOnlyTheMeasurementsError) {
  std::vector<std::string> o = test_support::no_plant_errors();
  o.push_back("robot.arm=cartesian-point");
  const auto run = simulate(load_scenario(scenario_path("drifting-part"), o));
  EXPECT_LT(final_error_mm(run), 0.3);
  EXPECT_LT(std::abs(final_rotation_error_deg(run)), 0.1);
}

TEST(DriftCorrection, WithoutTheSectionsNothingDriftsAndNoWristCameraRuns) {
  const auto s = load_scenario(scenario_path("thesis-cell-camera"));
  EXPECT_FALSE(s.plant.drift.any());
  EXPECT_FALSE(s.plant.wrist_camera);
  EXPECT_FALSE(s.controller.drift);
  Plant plant(s);
  EXPECT_EQ(plant.ports().wrist_camera, nullptr);
}

TEST(DriftCorrection, TheStrobeMustRechargeBetweenFrames) {
  const auto s = load_scenario(scenario_path("drifting-part"));
  Plant plant(s);
  plant.observe(1.0);
  auto* camera = plant.ports().wrist_camera;
  ASSERT_NE(camera, nullptr);
  EXPECT_TRUE(camera->take_frame().taken);
  plant.observe(1.0 + s.plant.wrist_camera->recharge_s - 0.01);
  EXPECT_FALSE(camera->take_frame().taken);
  plant.observe(1.0 + s.plant.wrist_camera->recharge_s);
  EXPECT_TRUE(camera->take_frame().taken);
}

// The drifting-part scenario edited by a regex replacement: its error text, or "" if valid.
std::string error_after(const std::string& pattern, const std::string& replacement) {
  std::ifstream f(scenario_path("drifting-part"));
  const std::string text{std::istreambuf_iterator<char>(f), {}};
  const std::string edited =
      std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  try {
    parse_scenario(edited, "edited.toml");
    return {};
  } catch (const workcell::config::Error& e) {
    return e.what();
  }
}

// "edited.toml:LINE: " of the first line holding `needle` in the drifting-part scenario.
std::string at(const std::string& needle) {
  std::ifstream f(scenario_path("drifting-part"));
  std::string line;
  for (int n = 1; std::getline(f, line); ++n)
    if (line.find(needle) != std::string::npos) return "edited.toml:" + std::to_string(n) + ": ";
  return "not found";
}

TEST(DriftCorrectionScenario, BadKeysAreRefusedAtTheirLines) {
  EXPECT_EQ(error_after("x", "x"), "");
  EXPECT_THAT(error_after("step_deg = 3.0", "step_deg = 60.0"),
              HasSubstr(at("step_deg") + "drift.step_deg: expected a number [-45, 45] deg, got 60"));
  EXPECT_THAT(error_after("rate_end_s = 8.0", "rate_end_s = 6.0"),
              HasSubstr(at("rate_end_s") + "drift.rate_end_s: must not be earlier than rate_start_s"));
  EXPECT_THAT(error_after("step_mm = \\[4.0, -3.0\\]", "step_mm = [4.0]"), HasSubstr(at("step_mm") + "drift.step_mm"));
  EXPECT_THAT(error_after("recharge_s = 8.0", "recharge_s = -1"),
              HasSubstr(at("recharge_s") + "wrist_camera.recharge_s"));
  EXPECT_THAT(error_after("columns = 256", "colums = 256"), HasSubstr("wrist_camera.colums: unknown key"));
  EXPECT_THAT(error_after("field_mm = \\[128.0, 64.0\\]", "field_mm = [0.5, 64.0]"),
              HasSubstr(at("field_mm") + "wrist_camera.field_mm"));
  EXPECT_THAT(error_after("orient_effector = true", "orient_effector = false"),
              HasSubstr(at("orient_effector") + "path.orient_effector: must be true with a wrist camera"));
  EXPECT_THAT(error_after("orient_effector = true", "orient_effector = 1"),
              HasSubstr(at("orient_effector") + "path.orient_effector"));
  EXPECT_THAT(error_after("rotation_speed_deg_s = 90.0", "rotation_speed_deg_s = 0.0"),
              HasSubstr(at("rotation_speed_deg_s") + "path.rotation_speed_deg_s"));
  EXPECT_THAT(error_after("max_speed_mm_s = 1000.0", "max_speed_mm_s = 1000.0\nmax_rotation_speed_deg_s = 60.0"),
              HasSubstr("motion_controller.max_rotation_speed_deg_s: must be at least path.rotation_speed_deg_s"));
  EXPECT_THAT(error_after("max_speed_mm_s = 1000.0", "max_speed_mm_s = 1000.0\nalter_rotation_quantum_deg = -1"),
              HasSubstr("motion_controller.alter_rotation_quantum_deg"));
}

TEST(DriftCorrectionScenario, TheWristCameraNeedsALibraryPart) {
  // Ground truth without a part name: the wrist camera has nothing to measure.
  const auto text = [] {
    std::ifstream f(scenario_path("thesis-cell-100"));
    return std::string{std::istreambuf_iterator<char>(f), {}} + "\n[wrist_camera]\nrecharge_s = 8.0\n";
  }();
  try {
    parse_scenario(text, "edited.toml");
    FAIL() << "accepted";
  } catch (const workcell::config::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("workpiece.part: the wrist camera measures a library part: name it"));
  }
  try {
    parse_scenario(std::regex_replace(text, std::regex("width_mm = 60.0"), "width_mm = 60.0\npart = \"gear\""),
                   "edited.toml");
    FAIL() << "accepted";
  } catch (const workcell::config::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("workpiece.part"));
    EXPECT_THAT(e.what(), HasSubstr("gear"));
  }
}

}  // namespace
