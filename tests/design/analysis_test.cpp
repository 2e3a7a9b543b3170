// One cycle of the design model: the paper's worked example, D*, the verdicts, the schemes, the
// approach stage and the cycle rate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/paths.hpp"
#include "workcell/design/analysis.hpp"
#include "workcell/design/cycle_rate.hpp"
#include "workcell/design/report.hpp"

using namespace workcell;
using namespace workcell::design;
using ::testing::HasSubstr;

namespace {

Cell paper() { return load_cell(workcell::test::source_dir() + "/cells/paper-example.toml"); }

}  // namespace

TEST(Design, ReproducesThePapersWorkedExample) {
  const auto d = evaluate(paper());
  ASSERT_TRUE(d.cycle.timing) << d.cycle.violated;
  const auto& t = *d.cycle.timing;
  EXPECT_NEAR(t.intercept_time, 0.985, 0.001);      // paper: "about 0.91 s" (docs/design.md)
  EXPECT_NEAR(t.intercept_distance, 0.425, 0.001);  // paper: 425 mm
  EXPECT_NEAR(t.productive_time, 3.25, 0.005);      // paper: 3.25 s
  EXPECT_EQ(t.idle_time, 0.0);
  EXPECT_EQ(d.verdict, Verdict::under_sized);
  // D* puts the interception on the upstream limit: the productive time is the whole span L0/V_c.
  ASSERT_TRUE(d.optimal_distance && d.optimal_timing);
  EXPECT_NEAR(d.optimal_timing->interception_x, paper().upstream_limit, 1e-6);
  EXPECT_NEAR(d.optimal_timing->productive_time, 1.23 / 0.3, 1e-6);
  EXPECT_NEAR(d.optimal_timing->idle_time, 0.0, 1e-6);
}

TEST(Design, OptimalDistanceOfSchemeOneHasAClosedForm) {
  // Meeting on the upstream limit: the robot runs |home − (x_u, y_m, z_m)| at V_r while the part
  // runs from the camera to x_u: D* = e_u + V_c·(t_im + √(e_u² + ρ²)/V_r), e_u = home − x_u.
  for (double vr : {0.35, 0.6, 1.2}) {
    Cell c = paper();
    c.robot_speed = vr;
    const double e_u = c.home.x() - c.upstream_limit, rho = c.home.y() - c.target_y;
    const double expected = e_u + c.belt_speed * (0.43 + std::hypot(e_u, rho) / vr);
    ASSERT_TRUE(optimal_distance(c));
    EXPECT_NEAR(*optimal_distance(c), expected, 1e-6) << vr;
  }
  EXPECT_NEAR(*optimal_distance(paper()), 1.3795, 1e-4);
}

TEST(Design, VerdictsAroundTheOptimalDistance) {
  const Cell c = paper();
  const double dstar = *optimal_distance(c);
  EXPECT_EQ(evaluate(with_distance(c, dstar)).verdict, Verdict::optimal);
  EXPECT_EQ(evaluate(with_distance(c, dstar - 2 * c.optimal_tolerance)).verdict, Verdict::under_sized);
  const auto over = evaluate(with_distance(c, dstar + 0.2));
  EXPECT_EQ(over.verdict, Verdict::over_sized);
  // (25): r_id = r_1 − r_dm of the free interception, and the robot holds before it leaves.
  const auto& t = *over.cycle.timing;
  EXPECT_NEAR(t.idle_time, (over.cell.upstream_limit - t.free_interception_x) / c.belt_speed, 1e-12);
  EXPECT_GT(t.idle_time, 0.0);
  EXPECT_GT(t.hold_time, t.idle_time);  // holding shortens the run, so it waits longer than t_id
  EXPECT_NEAR(t.interception_x, over.cell.upstream_limit, 1e-9);
  EXPECT_NEAR(over.normalised->r_id,
              over.normalised->r_1 - (t.free_interception_x - over.cell.camera_x) / over.cell.distance(), 1e-12);
}

TEST(Design, ProductiveTimeRisesToItsMaximumAtTheOptimalDistanceThenStays) {
  const Cell c = paper();
  const double dstar = *optimal_distance(c), best = 1.23 / 0.3;
  double previous = 0.0;
  for (double f = 0.8; f < 0.999; f += 0.02) {
    const double tw = cycle(with_distance(c, f * dstar)).timing->productive_time;
    EXPECT_GT(tw, previous);
    EXPECT_LT(tw, best);
    previous = tw;
  }
  for (double f : {1.05, 1.5, 3.0}) EXPECT_NEAR(cycle(with_distance(c, f * dstar)).timing->productive_time, best, 1e-9);
}

TEST(Design, ApproachStageTakesItsTimeFromTheProductiveTime) {
  Cell c = paper();
  c.approach_height = 0.05;
  c.approach_speed = 0.1;
  const auto t = *cycle(c).timing;
  EXPECT_NEAR(t.approach_time, 0.5, 1e-12);  // (16)
  EXPECT_NEAR(t.arrival_time, t.intercept_time + 0.5, 1e-12);
  EXPECT_NEAR(t.productive_time, t.synchronisation_time - 0.5, 1e-12);  // (22)
  // The interception ends 50 mm above the target: z_om = Z_o − z_m = −50 mm (home is level with the target).
  const auto d = evaluate(c);
  EXPECT_NEAR(d.normalised->r_zom, -0.05, 1e-12);
  EXPECT_GT(t.intercept_time, cycle(paper()).timing->intercept_time);
}

TEST(Design, InfeasibleCellsSayWhichConditionFails) {
  const auto slow = evaluate(load_cell(workcell::test::source_dir() + "/cells/slow-robot.toml"));
  EXPECT_EQ(slow.verdict, Verdict::infeasible);
  EXPECT_FALSE(slow.cycle.timing);
  EXPECT_THAT(slow.cycle.violated, HasSubstr("appendix D"));
  EXPECT_LT(slow.cycle.root.g, 0.0);

  Cell late = paper();
  late.vision.analysis_time_per_frame = 4.0;  // the part is past the envelope before the analysis ends
  const auto d = evaluate(late);
  EXPECT_EQ(d.verdict, Verdict::infeasible);
  EXPECT_THAT(d.cycle.violated, HasSubstr("beyond the downstream limit"));

  Cell deep = paper();
  deep.approach_height = 0.5;
  deep.approach_speed = 0.1;
  EXPECT_THAT(evaluate(deep).cycle.violated, HasSubstr("no productive time"));
}

TEST(Design, SchemesTwoAndThreeStartNearerTheUpstreamLimit) {
  Cell c = load_cell(workcell::test::source_dir() + "/cells/thesis-cell.toml");
  const auto one = *cycle(c).timing;
  c.scheme = Scheme::waiting_position;
  const auto two = *cycle(c).timing;
  c.scheme = Scheme::upstream_limit;
  const auto three = *cycle(c).timing;
  EXPECT_LT(two.start_position.x(), one.start_position.x());
  EXPECT_GT(two.start_position.x(), c.waiting_position().x() - 1e-12);
  EXPECT_EQ(three.start_position.x(), c.upstream_limit);
  EXPECT_GT(two.productive_time, one.productive_time);
  EXPECT_GT(three.productive_time, two.productive_time);
  // 3.3: scheme 3 goes back to the upstream limit every cycle, so its cycle is the longest.
  EXPECT_GT(three.cycle_time, one.cycle_time);
}

TEST(CycleRate, EveryPartAboveTheMinimumSpacingThenEveryKth) {
  const Cell c = paper();
  const auto r = scheme_rate(c, Scheme::home);
  ASSERT_TRUE(r.timing);
  EXPECT_NEAR(r.min_period, r.timing->cycle_time - r.timing->activation_time, 1e-12);
  EXPECT_NEAR(r.min_spacing, r.min_period * c.belt_speed, 1e-12);
  EXPECT_NEAR(parts_per_minute(r, r.min_spacing, c.belt_speed), r.max_rate, 1e-9);
  EXPECT_NEAR(parts_per_minute(r, 2.0 * r.min_spacing, c.belt_speed), r.max_rate / 2.0, 1e-9);
  // Just below the minimum spacing every other part is missed.
  EXPECT_NEAR(parts_per_minute(r, 0.99 * r.min_spacing, c.belt_speed), 60.0 / (2 * 0.99 * r.min_period), 1e-9);
  // Scheme 2 needs the robot from the detection on, scheme 3 has the longer return.
  EXPECT_GT(scheme_rate(c, Scheme::waiting_position).min_spacing, r.min_spacing);
  EXPECT_GT(scheme_rate(c, Scheme::upstream_limit).min_spacing, r.min_spacing);
}

TEST(Report, JsonHasTheRequiredKeys) {
  const auto j = to_json(make_report(paper(), 2.5));
  for (const char* k : {"intercept_time_s", "intercept_distance_mm", "productive_time_s", "idle_time_s",
                        "optimal_distance_mm", "verdict"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["verdict"], "under-sized");
  EXPECT_NEAR(j["intercept_distance_mm"].get<double>(), 424.5, 0.1);
  EXPECT_TRUE(j["violated_condition"].is_null());
  ASSERT_EQ(j["cycle_rate"].size(), 3u);
  EXPECT_TRUE(j["cycle_rate"][0]["parts_per_minute"].is_number());

  const auto bad = to_json(make_report(load_cell(workcell::test::source_dir() + "/cells/slow-robot.toml"), {}));
  EXPECT_EQ(bad["verdict"], "infeasible");
  EXPECT_TRUE(bad["intercept_time_s"].is_null());
  EXPECT_THAT(bad["violated_condition"].get<std::string>(), HasSubstr("appendix D"));
}
