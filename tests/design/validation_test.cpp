// The design model against the simulator: the MT path model, delays compensated, on the thesis
// cell's plant. The model is extended with the controller's sampling and delays (cell.hpp), and
// its clock phase is the run's (the detection falls 20.9 ms after a controller sample).
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "workcell/design/analysis.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell;
using ::testing::HasSubstr;

namespace {

// The analytic model knows no arm kinematics: compare it with the Cartesian-point arm, which goes
// where it is told, so the cells of the grid need not all be reachable by the PUMA.
// The comparison is of times: the grid's faster belts leave the thesis cell's plant errors (a 2.7 ms
// delay mismatch, 1 % regulation) over 2 mm of synchronisation error, which is not what is tested.
sim::Scenario thesis_cell(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), {"robot.arm=cartesian-point", "simulation.sync_tolerance_mm=5"});
  return sim::load_scenario(workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml", overrides);
}

// A run and the model of the same cell, with the quantities both define.
struct Compared {
  sim::RunResult run;
  design::Cell cell;
  design::Cycle model;
  double intercept_time = 0, intercept_distance = 0, productive_time = 0, hold_time = 0;  // simulated
};

Compared compare(const sim::Scenario& s, std::optional<double> distance = {}) {
  Compared c{sim::simulate(s), design::cell_from_scenario(s), {}};
  const auto& sum = c.run.summary;
  EXPECT_EQ(sum.status, "ok") << sum.reason;
  if (sum.status != "ok") return c;
  c.cell.controller.detection_phase = std::fmod(*sum.detect_time, s.controller.timing.sample_period);
  if (distance) c.cell = design::with_distance(c.cell, *distance);
  c.model = design::cycle(c.cell);
  // The Summary has no departure time: the first sample of the interception phase, plus τd, and
  // the samples the supervisor held in `wait`, from the trace.
  const auto& rows = c.run.trace.rows;
  const auto first =
      std::find_if(rows.begin(), rows.end(), [](const auto& r) { return std::string_view(r.phase) == "intercept"; });
  const auto held =
      std::count_if(rows.begin(), rows.end(), [](const auto& r) { return std::string_view(r.phase) == "wait"; });
  c.intercept_time = *sum.interception_time - (first->time + s.plant.motion_controller.preparatory_delay);
  c.intercept_distance = sum.interception_point->x() - s.plant.camera.station_x;
  c.productive_time = *sum.productive_space / s.plant.conveyor.nominal_speed;
  c.hold_time = static_cast<double>(held) * s.controller.timing.sample_period;
  return c;
}

double pct(double simulated, double model) { return 100.0 * std::abs(simulated / model - 1.0); }

}  // namespace

TEST(AgainstSimulator, SchemeOneGridWithinTwoPercent) {
  double worst_tm = 0, worst_dm = 0, worst_tw = 0, worst_cycle = 0;
  int cells = 0;
  for (const char* home : {"[210, 300, -100]", "[0, 250, -50]", "[400, 350, -150]"})
    for (double mu : {1.2, 1.6, 2.0, 3.0, 4.0})
      for (int frames = 1; frames <= 5; ++frames) {
        const auto c = compare(thesis_cell({fmt::format("path.robot_speed_mm_s={}", 100.0 * mu),
                                            fmt::format("workpiece.length_mm={}", 46 * frames - 6),
                                            fmt::format("robot.home_mm={}", home)}));
        ASSERT_TRUE(c.model.timing) << c.model.violated;
        const auto& t = *c.model.timing;
        const std::string where = fmt::format("home {} mu {} frames {}", home, mu, frames);
        ASSERT_EQ(c.run.summary.frames, frames) << where;
        EXPECT_EQ(t.hold_time, 0.0) << where;
        EXPECT_LT(pct(c.intercept_time, t.intercept_time), 2.0) << where;
        EXPECT_LT(pct(c.intercept_distance, t.intercept_distance), 2.0) << where;
        EXPECT_LT(pct(c.productive_time, t.productive_time), 2.0) << where;
        worst_tm = std::max(worst_tm, pct(c.intercept_time, t.intercept_time));
        worst_dm = std::max(worst_dm, pct(c.intercept_distance, t.intercept_distance));
        worst_tw = std::max(worst_tw, pct(c.productive_time, t.productive_time));
        worst_cycle = std::max(worst_cycle, pct(*c.run.summary.cycle_time, t.cycle_time));
        ++cells;
      }
  EXPECT_GE(cells, 50);
  EXPECT_LT(worst_cycle, 2.0);
  fmt::print("{} cells, max difference: intercept time {:.2f} %, intercept distance {:.2f} %, productive time "
             "{:.2f} %, cycle time {:.2f} %\n",
             cells, worst_tm, worst_dm, worst_tw, worst_cycle);
}

TEST(AgainstSimulator, SchemesTwoAndThree) {
  double worst_dm = 0, worst_tw = 0, worst_cycle = 0;
  for (int scheme : {2, 3})
    for (int frames : {1, 3, 5})
      for (const char* home : {"[210, 300, -100]", "[400, 350, -150]"}) {
        std::vector<std::string> o = {fmt::format("supervisor.scheme={}", scheme),
                                      fmt::format("workpiece.length_mm={}", 46 * frames - 6),
                                      fmt::format("robot.home_mm={}", home)};
        // Scheme 3 waits at the upstream limit from the start: give the robot time to get there.
        if (scheme == 3) o.push_back("workpiece.start_x_mm=-1800");
        const auto s = thesis_cell(o);
        const auto c = compare(s);
        ASSERT_TRUE(c.model.timing) << c.model.violated;
        const auto& t = *c.model.timing;
        const std::string where = fmt::format("scheme {} home {} frames {}", scheme, home, frames);
        EXPECT_LT(pct(c.intercept_distance, t.intercept_distance), 2.0) << where;
        EXPECT_LT(pct(c.productive_time, t.productive_time), 2.0) << where;
        EXPECT_LT(pct(*c.run.summary.cycle_time, t.cycle_time), 2.0) << where;
        EXPECT_NEAR(c.hold_time, t.hold_time, 1.5 * s.controller.timing.sample_period) << where;
        worst_dm = std::max(worst_dm, pct(c.intercept_distance, t.intercept_distance));
        worst_tw = std::max(worst_tw, pct(c.productive_time, t.productive_time));
        worst_cycle = std::max(worst_cycle, pct(*c.run.summary.cycle_time, t.cycle_time));
      }
  fmt::print("schemes 2 and 3, max difference: intercept distance {:.2f} %, productive time {:.2f} %, cycle time "
             "{:.2f} %\n",
             worst_dm, worst_tw, worst_cycle);
}

TEST(AgainstSimulator, OptimalDistanceIsOptimalInSimulation) {
  for (double mu : {2.0, 3.0}) {
    const std::vector<std::string> base = {fmt::format("path.robot_speed_mm_s={}", 100.0 * mu)};
    const auto nominal = thesis_cell(base);
    auto cell = design::cell_from_scenario(nominal);
    cell.controller.detection_phase =
        std::fmod(*sim::simulate(nominal).summary.detect_time, nominal.controller.timing.sample_period);
    const auto dstar = design::optimal_distance(cell);
    ASSERT_TRUE(dstar);
    const auto at = [&](double factor) {
      auto o = base;
      o.push_back(fmt::format("camera.station_x_mm={}", (nominal.controller.cycle.home.x() - factor * *dstar) * 1e3));
      return compare(thesis_cell(o));
    };
    const auto closer = at(0.95), optimal = at(1.0), farther = at(1.05);
    const auto& envelope = nominal.controller.cycle.envelope;
    const double best = (envelope.downstream_limit - envelope.upstream_limit) / nominal.plant.conveyor.nominal_speed;
    // At D*: (nearly) the whole envelope is productive and the robot (nearly) never waits.
    EXPECT_GT(optimal.productive_time, 0.995 * best) << mu;
    EXPECT_LE(optimal.hold_time, nominal.controller.timing.sample_period + 1e-9) << mu;
    // 5 % closer: under-sized, less productive time; 5 % farther: no more productive time (but for
    // where the interception's last sample falls, one τs at most), and idle.
    EXPECT_LT(closer.productive_time, optimal.productive_time - 0.1) << mu;
    EXPECT_LT(farther.productive_time, optimal.productive_time + nominal.controller.timing.sample_period) << mu;
    EXPECT_GT(farther.hold_time, 0.2) << mu;
    EXPECT_GT(farther.model.timing->idle_time, 0.0) << mu;
  }
}

TEST(AgainstSimulator, InfeasibleCellsAreReportedWithTheViolatedCondition) {
  // Appendix D: V_r/V_c = 0.4, 500 mm above the part.
  const auto slow = sim::load_scenario(workcell::test::source_dir() + "/scenarios/slow-robot-refused.toml");
  const auto run = sim::simulate(slow);
  EXPECT_EQ(run.summary.status, "refused");
  EXPECT_THAT(run.summary.reason, HasSubstr("appendix D"));
  const auto model = design::cycle(design::cell_from_scenario(slow));
  EXPECT_FALSE(model.timing);
  EXPECT_THAT(model.violated, HasSubstr("appendix D"));
  EXPECT_LT(model.root.g, 0.0);

  // An analysis so slow that the part could only be met past the envelope.
  const auto late = thesis_cell({"vision.processing_ms_per_frame=5000"});
  EXPECT_EQ(sim::simulate(late).summary.status, "refused");
  const auto late_model = design::cycle(design::cell_from_scenario(late));
  EXPECT_FALSE(late_model.timing);
  EXPECT_THAT(late_model.violated, HasSubstr("beyond the downstream limit"));
}
