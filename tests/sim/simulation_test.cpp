#include "workcell/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "test_scenarios.hpp"
#include "workcell/sim/output.hpp"

using namespace workcell::sim;
using workcell::sim::test_support::ideal_cell;
using workcell::sim::test_support::scenario_path;

namespace {

// Max |x error| over the synchronisation rows from `from` to `to` (s).
double max_error(const Trace& trace, double from, double to) {
  const auto c = trace.column("sync_error_x_mm");
  double m = 0;
  for (const auto& r : trace.rows)
    if (r.time >= from && r.time <= to && std::string_view(r.phase) == "synchronise")
      m = std::max(m, std::abs(r.values[c]));
  return m;
}

class PerfectSynchronisation : public ::testing::TestWithParam<double> {};

TEST_P(PerfectSynchronisation, SteadyErrorBelowFiftyMicrons) {
  // Plant delays equal to the controller's, no quantisation, noise or speed error: the thesis's
  // simulations show perfect synchronisation (fig. 4.20, left column).
  const double vc = GetParam();
  const auto run = simulate(ideal_cell(vc));
  const auto& s = run.summary;
  ASSERT_EQ(s.status, "ok") << s.reason;
  ASSERT_TRUE(s.sync_error);
  EXPECT_GT(s.sync_error->samples, 20);
  EXPECT_LT(s.sync_error->max, 0.05e-3) << "v_c = " << vc;
  // The interception itself lands on the part: the error at the interception instant is small too.
  const auto& p = *s.interception_point;
  EXPECT_GT(p.x(), run.scenario.controller.cycle.envelope.upstream_limit);
  EXPECT_LT(p.x(), run.scenario.controller.cycle.envelope.downstream_limit);
  ASSERT_TRUE(s.productive_space);
  // For MT synchronisation starts at the interception point.
  EXPECT_NEAR(*s.productive_space, run.scenario.controller.cycle.envelope.downstream_limit - p.x(), 1e-12);
}
INSTANTIATE_TEST_SUITE_P(BeltSpeeds, PerfectSynchronisation, ::testing::Values(100.0, 150.0, 200.0));

TEST(Simulation, EffectorMeetsThePartInAllThreeAxes) {
  const auto run = simulate(ideal_cell(150.0));
  const auto& tr = run.trace;
  const auto t_sync = *run.summary.sync_start_time + 0.2;
  for (const auto& r : tr.rows) {
    if (r.time < t_sync || std::string_view(r.phase) != "synchronise") continue;
    EXPECT_NEAR(r.values[tr.column("effector_y_mm")], r.values[tr.column("workpiece_y_mm")], 1e-6);
    EXPECT_NEAR(r.values[tr.column("effector_z_mm")], r.values[tr.column("workpiece_z_mm")], 1e-6);
  }
}

TEST(Simulation, DelaysIgnoredLagsByBeltSpeedTimesTotalDelay) {
  // Fig. 4.18: with every delay set to zero in the model, the effector trails the part by v_c·τa.
  for (double vc : {100.0, 150.0}) {
    const auto run = simulate(ideal_cell(vc, 200.0, {"path.delays=ignored"}));
    // A lag of 9.6 or 14.4 mm is not what the cell was asked for: the run says so.
    ASSERT_EQ(run.summary.status, "degraded") << run.summary.reason;
    EXPECT_NE(run.summary.reason.find("more than simulation.sync_tolerance_mm = 2 mm"), std::string::npos)
        << run.summary.reason;
    const double expected = -vc * 1e-3 * 0.0961;
    ASSERT_TRUE(run.summary.sync_error);
    EXPECT_NEAR(run.summary.sync_error->mean, expected, 0.1 * std::abs(expected)) << vc;
    EXPECT_NEAR(run.summary.sync_error->final, expected, 0.1 * std::abs(expected)) << vc;
  }
}

TEST(Simulation, ConveyorStopAndRestartDuringSynchronisation) {
  // Fig. 4.21: the effector stops with the part and restarts with it; within 1 s of the restart
  // the error is back below 0.5 mm.
  const auto sc = load_scenario(scenario_path("stop-restart"), {"motion_controller.alter_quantum_mm=0.000001"});
  const auto run = simulate(sc);
  // The abrupt stop leaves the effector v_c·τa ahead until the controller sees it: over 2 mm.
  ASSERT_EQ(run.summary.status, "degraded") << run.summary.reason;
  const double ta = sc.plant.conveyor.stop_time, tb = sc.plant.conveyor.restart_time;
  ASSERT_LT(*run.summary.sync_start_time, ta - 0.5) << "the stop must fall in synchronisation";
  const auto& tr = run.trace;
  // The effector comes to rest while the belt is stopped (after the controller's delay).
  double x_first = NAN, x_last = NAN;
  for (const auto& r : tr.rows) {
    if (r.time >= ta + 0.4 && r.time <= tb) {
      if (std::isnan(x_first)) x_first = r.values[tr.column("effector_x_mm")];
      x_last = r.values[tr.column("effector_x_mm")];
    }
  }
  EXPECT_NEAR(x_first, x_last, 1e-3);
  EXPECT_LT(max_error(tr, tb + 1.0, tb + 4.0), 0.5);
  EXPECT_LT(max_error(tr, ta + 1.0, tb), 0.5);  // at rest with the part
}

// Issue 15: "ok" only when the interception happened where planned and the synchronisation error
// after settling stayed within the tolerance; clipped commands always mark the run.
TEST(HonestStatus, ALagOverTheToleranceIsDegradedAndTheToleranceIsTheScenarios) {
  const auto lagging = simulate(load_scenario(scenario_path("delays-ignored")));
  ASSERT_TRUE(lagging.summary.sync_error);
  EXPECT_GT(lagging.summary.sync_error->max, 0.014);
  EXPECT_EQ(lagging.summary.status, "degraded");
  EXPECT_EQ(lagging.summary.reason,
            "the synchronisation error reached 14.52 mm after settling, more than simulation.sync_tolerance_mm = 2 mm");
  // The same run judged against 20 mm is ok, byte for byte the same otherwise.
  const auto tolerant = simulate(load_scenario(scenario_path("delays-ignored"), {"simulation.sync_tolerance_mm=20"}));
  EXPECT_EQ(tolerant.summary.status, "ok") << tolerant.summary.reason;
  EXPECT_EQ(tolerant.summary.sync_error->max, lagging.summary.sync_error->max);
}

TEST(HonestStatus, ClippedCommandsMarkTheRun) {
  // A port limit equal to V_r: quantisation and the 0.2 % scale error push some increments over it.
  const auto run = simulate(load_scenario(scenario_path("thesis-cell-100"), {"motion_controller.max_speed_mm_s=200"}));
  ASSERT_GT(run.summary.clipped_samples, 0);
  ASSERT_LT(run.summary.sync_error->max, 0.002);  // the error alone would be ok
  EXPECT_EQ(run.summary.status, "degraded");
  EXPECT_EQ(run.summary.reason, std::to_string(run.summary.clipped_samples) +
                                    " samples clipped to the port's limit (motion_controller.max_speed_mm_s = 200)");
}

TEST(HonestStatus, AnInterceptionAwayFromThePlanFails) {
  // A 5 % scale error of the robot's own controller puts the effector centimetres from where the
  // path model sent it.
  const auto run = simulate(load_scenario(scenario_path("thesis-cell-100"), {"motion_controller.scale_error_pct=5"}));
  ASSERT_TRUE(run.summary.interception_miss);
  EXPECT_GT(*run.summary.interception_miss, 0.005);
  EXPECT_EQ(run.summary.status, "failed");
  EXPECT_NE(run.summary.reason.find("from the planned point, more than simulation.interception_tolerance_mm = 5 mm"),
            std::string::npos)
      << run.summary.reason;
  // The shipped cell meets its plan within a millimetre and is ok.
  const auto good = simulate(load_scenario(scenario_path("thesis-cell-100")));
  EXPECT_EQ(good.summary.status, "ok") << good.summary.reason;
  EXPECT_LT(*good.summary.interception_miss, 0.001);
}

TEST(Simulation, InfeasibleInterceptionIsRefusedAndRobotStaysHome) {
  const auto sc = load_scenario(scenario_path("slow-robot-refused"));
  const auto run = simulate(sc);
  EXPECT_EQ(run.summary.status, "refused");
  EXPECT_NE(run.summary.reason.find("appendix D"), std::string::npos) << run.summary.reason;
  EXPECT_FALSE(run.summary.interception_time);
  const auto& tr = run.trace;
  for (const auto& r : tr.rows) {
    EXPECT_NEAR(r.values[tr.column("effector_x_mm")], sc.controller.cycle.home.x() * 1e3, 1e-9);
    EXPECT_NEAR(r.values[tr.column("effector_y_mm")], sc.controller.cycle.home.y() * 1e3, 1e-9);
    EXPECT_NEAR(r.values[tr.column("effector_z_mm")], sc.controller.cycle.home.z() * 1e3, 1e-9);
  }
  const auto j = summary_json(run);
  EXPECT_EQ(j["status"], "refused");
  EXPECT_TRUE(j["reason"].is_string());
}

TEST(Simulation, InterceptionBeyondTheEnvelopeIsRefused) {
  // An analysis so slow that the part is almost at the downstream limit when it is known.
  const auto run = simulate(ideal_cell(100.0, 200.0, {"vision.processing_ms_per_frame=5000"}));
  EXPECT_EQ(run.summary.status, "refused");
  EXPECT_NE(run.summary.reason.find("beyond the downstream limit"), std::string::npos) << run.summary.reason;
}

TEST(Simulation, WaitsUntilThePartCanBeMetInsideTheEnvelope) {
  // From home the robot would meet the part at x ≈ -395 mm; with the envelope starting at -300 mm
  // it holds, then intercepts at the limit.
  const auto run = simulate(ideal_cell(100.0, 200.0, {"envelope.upstream_limit_mm=-300"}));
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  EXPECT_GE(run.summary.interception_point->x(), -0.300);
  EXPECT_LT(run.summary.interception_point->x(), -0.300 + 0.2 * 0.0288 * 2);
  EXPECT_LT(run.summary.sync_error->max, 0.05e-3);
}

TEST(Simulation, SameScenarioSameBytes) {
  const auto sc = load_scenario(scenario_path("regulated-belt"));
  std::ostringstream a, b;
  write_trace_csv(simulate(sc).trace, a);
  write_trace_csv(simulate(sc).trace, b);
  EXPECT_EQ(a.str(), b.str());
  EXPECT_GT(a.str().size(), 10000u);
  // A different seed changes the belt, so the bytes.
  std::ostringstream c;
  write_trace_csv(simulate(load_scenario(scenario_path("regulated-belt"), {"conveyor.seed=43"})).trace, c);
  EXPECT_NE(a.str(), c.str());
}

TEST(Simulation, RealisticErrorsLeaveAResidualThatStaysBounded) {
  // 1 % regulation, quantised ALTER and a 2 ms delay mismatch: open loop, the error is no longer
  // negligible but stays within the few millimetres the thesis measured (1.0–2.5 mm, 4.4.3.2).
  const auto run = simulate(load_scenario(scenario_path("regulated-belt")));
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  EXPECT_GT(run.summary.sync_error->max, 0.05e-3);
  EXPECT_LT(run.summary.sync_error->max, 5e-3);
}

TEST(Simulation, TraceHasOneRowPerSamplePeriod) {
  const auto run = simulate(ideal_cell(100.0));
  const auto& rows = run.trace.rows;
  ASSERT_GT(rows.size(), 100u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NEAR(rows[i].time - rows[i - 1].time, 0.0288, 1e-9);
  EXPECT_EQ(std::string_view(rows.front().phase), "idle");
  EXPECT_EQ(std::string_view(rows.back().phase), "done");
  // The fine step divides τs exactly and is about 1 ms.
  EXPECT_NEAR(0.0288 / run.summary.fine_step, std::round(0.0288 / run.summary.fine_step), 1e-9);
  EXPECT_NEAR(run.summary.fine_step, 0.001, 0.0001);
}

TEST(Simulation, CycleVisitsEveryPhaseInOrder) {
  const auto run = simulate(ideal_cell(100.0));
  std::vector<std::string> phases;
  for (const auto& r : run.trace.rows)
    if (phases.empty() || phases.back() != r.phase) phases.emplace_back(r.phase);
  const std::vector<std::string> expected = {"idle",        "acquire", "analyse", "intercept",
                                             "synchronise", "return",  "done"};
  EXPECT_EQ(phases, expected);
}

TEST(Simulation, WaitingSchemesInterceptFurtherUpstream) {
  // Appendix J: waiting upstream (scheme 2 from the detection, scheme 3 from the start) meets the
  // part earlier than waiting at home, so leaves more productive space.
  const auto one = simulate(ideal_cell(100.0));
  const auto two = simulate(ideal_cell(100.0, 200.0, {"supervisor.scheme=2"}));
  // Scheme 3 needs time to reach the upstream limit before the part comes.
  const auto three = simulate(ideal_cell(100.0, 200.0, {"supervisor.scheme=3", "workpiece.start_x_mm=-1800"}));
  for (const auto* r : {&one, &two, &three}) ASSERT_EQ(r->summary.status, "ok") << r->summary.reason;
  EXPECT_GT(*two.summary.productive_space, *one.summary.productive_space + 0.05);
  EXPECT_GT(*three.summary.productive_space, *two.summary.productive_space);
  EXPECT_LT(two.summary.sync_error->max, 0.05e-3);
  // Scheme 3 waits at the upstream limit before the part is even detected, and goes back there.
  const auto& tr = three.trace;
  const auto& at_detection = *std::find_if(tr.rows.begin(), tr.rows.end(),
                                           [](const auto& r) { return std::string_view(r.phase) == "acquire"; });
  EXPECT_NEAR(at_detection.values[tr.column("effector_x_mm")], -620.0, 1e-6);
  EXPECT_NEAR(tr.rows.back().values[tr.column("effector_x_mm")], -620.0, 1e-6);
}

TEST(Simulation, ReducedTorqueSynchronisesAfterTheTransition) {
  for (const char* solver : {"exact", "linearised"}) {
    for (double lead : {0.0, 10.0, 50.0}) {
      const auto run = simulate(ideal_cell(
          100.0, 200.0,
          {"path.model=reduced-torque", std::string("path.solver=") + solver, "path.lead_mm=" + std::to_string(lead)}));
      const auto& s = run.summary;
      ASSERT_EQ(s.status, "ok") << s.reason;
      EXPECT_LT(s.sync_error->max, 0.05e-3) << solver << " " << lead;
      // (4.55): synchronisation 2s/v_c after the effector reaches B′ (within a sample).
      EXPECT_NEAR(*s.sync_start_time - *s.interception_time, 2 * lead * 1e-3 / 0.1, 0.0288 + 1e-9) << solver << lead;
      // Both solvers' x_vo are reported, with their difference.
      bool reported = false;
      for (const auto& [k, v] : s.model_parameters) reported |= k == "x_vo_difference_mm";
      EXPECT_TRUE(reported);
    }
  }
}

TEST(Simulation, ReducedTorqueGivesLessProductiveSpaceThanMinimumTime) {
  // 4.4.1 and (4.61): the ellipse is longer than the line and the transition takes d_t more.
  const auto mt = simulate(ideal_cell(100.0));
  double previous = *mt.summary.productive_space;
  for (double lead : {0.0, 10.0, 25.0, 50.0}) {
    const auto rt =
        simulate(ideal_cell(100.0, 200.0, {"path.model=reduced-torque", "path.lead_mm=" + std::to_string(lead)}));
    ASSERT_EQ(rt.summary.status, "ok") << rt.summary.reason;
    EXPECT_LT(*rt.summary.productive_space, previous) << lead;
    previous = *rt.summary.productive_space;
  }
}

TEST(Simulation, CameraInTheLoopLocatesAndIdentifiesThePart) {
  // The part's pose comes from rendered frames and the image analysis, not from ground truth.
  for (const char* part : {"l-bracket", "t-piece", "plate-with-hole"}) {
    auto o = test_support::no_plant_errors();
    o.insert(o.end(), {"robot.arm=cartesian-point", std::string("workpiece.part=") + part});
    const auto run = simulate(load_scenario(scenario_path("thesis-cell-camera"), o));
    ASSERT_EQ(run.summary.status, "ok") << part << ": " << run.summary.reason;
    const auto& obs = *run.summary.observation;
    EXPECT_EQ(obs.identity.view(), part);
    EXPECT_GE(obs.frames, 2);
    EXPECT_LT((obs.position - run.summary.true_target_at_capture).head<2>().norm(), 1e-3) << part;
    // The vision error is the synchronisation error: well under a millimetre.
    EXPECT_LT(run.summary.sync_error->max, 1.5e-3) << part;
  }
}

TEST(Simulation, VisionRefusalStopsTheCycleWithItsReason) {
  // One frame cannot hold the whole part: vision refuses and the robot stays home.
  const auto run = simulate(
      load_scenario(scenario_path("thesis-cell-camera"), {"robot.arm=cartesian-point", "vision.camera.max_frames=1"}));
  EXPECT_EQ(run.summary.status, "refused");
  EXPECT_NE(run.summary.reason.find("vision: "), std::string::npos) << run.summary.reason;
  EXPECT_FALSE(run.summary.interception_time);
}

TEST(Simulation, ReturnsHome) {
  const auto run = simulate(ideal_cell(150.0));
  const auto& last = run.trace.rows.back();
  const auto& tr = run.trace;
  const auto& home = run.scenario.controller.cycle.home;
  EXPECT_NEAR(last.values[tr.column("effector_x_mm")], home.x() * 1e3, 1e-6);
  EXPECT_NEAR(last.values[tr.column("effector_y_mm")], home.y() * 1e3, 1e-6);
  EXPECT_NEAR(last.values[tr.column("effector_z_mm")], home.z() * 1e3, 1e-6);
  ASSERT_TRUE(run.summary.cycle_time);
  EXPECT_GT(*run.summary.cycle_time, 5.0);
}

}  // namespace
