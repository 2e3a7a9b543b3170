// The thesis's cell with the PUMA 560 in the plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "test_scenarios.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell::sim;
using workcell::sim::test_support::scenario_path;

namespace {

// The thesis cell without its plant errors (quantisation, regulation, delay mismatch, scale); `extra`
// overrides.
RunResult run_cell(const std::string& scenario, std::vector<std::string> extra = {}) {
  std::vector<std::string> o = test_support::no_plant_errors();
  o.insert(o.end(), extra.begin(), extra.end());
  return simulate(load_scenario(scenario_path(scenario), o));
}

TEST(PumaCell, ExactNominalModelSynchronisesPerfectly) {
  // The controller's IK uses the arm's own model: nothing but the delays, which are compensated.
  const auto run =
      run_cell("thesis-cell-100", {"robot.controller_model=puma560", "robot.controller_tool_mm=[0, 0, 156.25]"});
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  EXPECT_LT(run.summary.sync_error->max, 0.05e-3);
}

TEST(PumaCell, NominalModelErrorLeavesMillimetres) {
  // The thesis's appendix-H lengths drive Corke's arm: about a millimetre of error, as the
  // thesis's experiments show (1.0–2.5 mm, 4.4.3.2) and chapter 5's feedback removes.
  const auto run = run_cell("thesis-cell-100");
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  EXPECT_GT(run.summary.sync_error->max, 0.3e-3);
  EXPECT_LT(run.summary.sync_error->max, 3e-3);
}

TEST(PumaCell, TraceCarriesJointsCountersAndTorques) {
  const auto run = run_cell("thesis-cell-100");
  const auto& tr = run.trace;
  for (const char* c : {"q1_deg", "q6_deg", "count1", "count6", "tau1_nm", "tau1_thesis_nm", "tau6_thesis_nm"})
    EXPECT_NO_THROW(tr.column(c)) << c;
  ASSERT_TRUE(run.summary.torques);
  // Joint 2 carries the arm's weight: tens of N·m all the time.
  EXPECT_GT(run.summary.torques->peak[1], 20.0);
  EXPECT_GT(std::abs(run.summary.torques->joint1_transient), 1.0);
}

TEST(PumaCell, JerkLimitedModelCutsTheJointOneTorque) {
  // The shipped scenario, plant errors and all: the whole run completes, and with the meeting
  // jerk-limited the joint-1 peak over the run (MT's is its velocity jump at the meeting; this
  // model's is its departure, at twice the arrival's acceleration) falls below MT's.
  const auto mt = simulate(load_scenario(scenario_path("thesis-cell-100")));
  const auto jl = simulate(load_scenario(scenario_path("jerk-limited")));
  ASSERT_EQ(jl.summary.status, "ok") << jl.summary.reason;
  ASSERT_TRUE(mt.summary.torques && jl.summary.torques);
  EXPECT_LT(jl.summary.torques->peak[0], 0.85 * mt.summary.torques->peak[0]);
  EXPECT_LT(std::abs(jl.summary.torques->joint1_transient), 0.3 * std::abs(mt.summary.torques->joint1_transient));
}

// Issue 14's first "must show", on the thesis cell with its plant errors: the jerk-limited model's
// productive space against MT's, and its joint-1 transient at the meeting against RT's at s = 15 mm.
struct Comparison {
  double mt_space, jl_space, rt15_transient, jl_transient;
};
Comparison compare_at(const std::string& scenario) {
  const auto summary = [&](std::vector<std::string> o) {
    auto run = simulate(load_scenario(scenario_path(scenario), o));
    EXPECT_EQ(run.summary.status, "ok") << run.summary.reason;
    return run.summary;
  };
  const auto mt = summary({}), rt = summary({"path.model=reduced-torque", "path.lead_mm=15"}),
             jl = summary({"path.model=jerk-limited"});
  return {*mt.productive_space, *jl.productive_space, std::abs(rt.torques->joint1_transient),
          std::abs(jl.torques->joint1_transient)};
}

TEST(PumaCell, JerkLimitedModelKeepsMinimumTimesSpaceWithReducedTorquesTransientAt100) {
  // Measured: 988.0 mm against MT's 1008.1 mm (−1.996 %); 5.1 N·m against RT's 5.9 N·m.
  const auto c = compare_at("thesis-cell-100");
  EXPECT_GE(c.jl_space, 0.98 * c.mt_space);
  EXPECT_LE(c.jl_transient, c.rt15_transient);
}

TEST(PumaCell, JerkLimitedModelsTransientAt150StaysUnderReducedTorques) {
  // At 150 mm/s the transient holds (5.5 N·m against RT's 7.4 N·m), but the productive space is
  // 874.1 mm against MT's 913.5 mm (−4.3 %), not within 2 % (docs/jerk_limited.md, "Not yet").
  const auto c = compare_at("thesis-cell-150");
  EXPECT_LE(c.jl_transient, c.rt15_transient);
  EXPECT_GE(c.jl_space, 0.95 * c.mt_space);
}

TEST(PumaCell, JerkLimitedRunKeepsEveryJointWithinItsLimits) {
  // From the trace: joint velocities by differences of the joint angles, torques by the arm's
  // Newton–Euler with friction, against the robot file's limits over the whole run.
  const auto run = simulate(load_scenario(scenario_path("jerk-limited")));
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  const auto& model = *run.scenario.plant.arm.model;
  const workcell::robot::Joints max_torque = model.max_joint_torque(), max_velocity = *model.max_velocity;
  const auto& tr = run.trace;
  const auto& rows = tr.rows;
  for (int j = 0; j < 6; ++j) {
    const auto q = tr.column("q" + std::to_string(j + 1) + "_deg"),
               tau = tr.column("tau" + std::to_string(j + 1) + "_nm");
    double fastest = 0.0, strongest = 0.0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double dt = rows[i].time - rows[i - 1].time;
      fastest = std::max(fastest, std::abs(rows[i].values[q] - rows[i - 1].values[q]) * workcell::units::deg / dt);
      strongest = std::max(strongest, std::abs(rows[i].values[tau]));
    }
    if (j <= 2) {  // the arm's joints move and carry load: the check sees them
      EXPECT_GT(fastest, 0.01 * max_velocity[j]) << "joint " << j + 1;
      EXPECT_GT(strongest, 0.01 * max_torque[j]) << "joint " << j + 1;
    }
    EXPECT_LT(fastest, max_velocity[j]) << "joint " << j + 1;
    EXPECT_LT(strongest, max_torque[j]) << "joint " << j + 1;
  }
}

// The largest |τ| of joint `joint` (0-based) by the arm's Newton–Euler with friction over the
// trace's rows in `phases`; every joint's is checked against the robot file's limit on the way.
double strongest_torque(const RunResult& run, const std::vector<std::string_view>& phases, int joint) {
  const workcell::robot::Joints max_torque = run.scenario.plant.arm.model->max_joint_torque();
  const auto& tr = run.trace;
  double strongest = 0.0;
  for (int j = 0; j < 6; ++j) {
    const auto tau = tr.column("tau" + std::to_string(j + 1) + "_nm");
    for (const auto& row : tr.rows)
      if (std::find(phases.begin(), phases.end(), std::string_view(row.phase)) != phases.end()) {
        EXPECT_LT(std::abs(row.values[tau]), max_torque[j]) << "joint " << j + 1 << " at " << row.time;
        if (j == joint) strongest = std::max(strongest, std::abs(row.values[tau]));
      }
  }
  return strongest;
}

TEST(PumaCell, AReturnTooFastForTheArmIsSlowedUntilItKeepsTheJointsLimits) {
  // 1000 mm/s and 20 m/s²: at its first sample the return would ask joint 2 for 246.3 N·m of its
  // 186.4; fitted, it runs at 45 % (451 mm/s), and the arm's torques over the return, by its
  // Newton–Euler with friction, stay within the robot file's limits. Any model: here MT's.
  const auto run =
      run_cell("thesis-cell-100", {"robot.return_speed_mm_s=1000", "robot.return_acceleration_mm_s2=20000"});
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  EXPECT_NE(run.summary.reason.find("the return ran at 45 % of its speed limits"), std::string::npos)
      << run.summary.reason;
  EXPECT_NE(run.summary.reason.find("joint 2 at 246.3 N·m, over its torque limit of 186.4 N·m"), std::string::npos)
      << run.summary.reason;
  EXPECT_GT(strongest_torque(run, {"return"}, 1), 0.3 * run.scenario.plant.arm.model->max_joint_torque()[1]);
  // At the scenario's own 200 mm/s and 1 m/s² the return is not touched.
  EXPECT_EQ(run_cell("thesis-cell-100").summary.reason.find("the return"), std::string::npos);
}

TEST(PumaCell, SchemeTwosMoveToTheWaitingPositionIsFittedToTheJointsToo) {
  // Leaving home from rest on detection at 1000 mm/s and 20 m/s²: joint 1 would need 151.3 N·m of
  // its 97.6 at the first sample; fitted, the move runs at 70 % and stays within every limit.
  const auto run = run_cell("thesis-cell-100", {"supervisor.scheme=2", "robot.return_speed_mm_s=1000",
                                                "robot.return_acceleration_mm_s2=20000"});
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  EXPECT_NE(run.summary.reason.find("the move to the waiting position ran at 70 % of its speed limits"),
            std::string::npos)
      << run.summary.reason;
  EXPECT_NE(run.summary.reason.find("joint 1 at 151.3 N·m, over its torque limit of 97.6 N·m"), std::string::npos)
      << run.summary.reason;
  // The move does load joint 1.
  EXPECT_GT(strongest_torque(run, {"acquire", "analyse"}, 0),
            0.3 * run.scenario.plant.arm.model->max_joint_torque()[0]);
}

TEST(PumaCell, AJerkLimitedInterceptionBeyondTheArmsTorqueIsRefusedBeforeItMoves) {
  // The scenario's check reaches the model: 40 kg at the tool needs more than the elbow's (joint 3's)
  // 89.4 N·m from the first sample of the plan on (138.5 N·m), so the plan is refused and the robot
  // never leaves home; at the rated 2.5 kg it runs.
  const auto heavy = run_cell("jerk-limited", {"robot.payload_kg=40"});
  EXPECT_EQ(heavy.summary.status, "refused") << heavy.summary.reason;
  EXPECT_NE(heavy.summary.reason.find("at joint 3"), std::string::npos) << heavy.summary.reason;
  EXPECT_NE(heavy.summary.reason.find("torque limit of 89.4 N·m"), std::string::npos) << heavy.summary.reason;
  const auto x = heavy.trace.column("command_x_mm");
  for (const auto& row : heavy.trace.rows) EXPECT_EQ(row.values[x], heavy.trace.rows.front().values[x]);
  EXPECT_EQ(run_cell("jerk-limited", {"robot.payload_kg=2.5"}).summary.status, "ok");
}

TEST(PumaCell, ReducedTorqueCutsTheJointOneTransient) {
  // Table 4.3: the transient at interception falls from MT to RT s = 0 and further as s grows,
  // then levels off (thesis: 46 % of MT at s = 0, 25 % from s = 15 mm).
  const double mt = std::abs(run_cell("thesis-cell-100").summary.torques->joint1_transient);
  auto rt = [](double s) {
    return std::abs(run_cell("thesis-cell-100", {"path.model=reduced-torque", "path.lead_mm=" + std::to_string(s)})
                        .summary.torques->joint1_transient);
  };
  const double rt0 = rt(0), rt15 = rt(15);
  EXPECT_LT(rt0, mt);
  EXPECT_LT(rt15, rt0);
  EXPECT_LT(rt15, 0.5 * mt);
}

// The largest |τ1| (the thesis's, from the counters) over the first `span` s of the interception.
double departure_torque(const RunResult& run, double span) {
  const auto tau = run.trace.column("tau1_thesis_nm");
  std::optional<double> start;
  double peak = 0.0;
  for (const auto& row : run.trace.rows) {
    if (!start && std::string_view(row.phase) == "intercept") start = row.time;
    if (start && row.time <= *start + span) peak = std::max(peak, std::abs(row.values[tau]));
  }
  return peak;
}

// The largest change of the command's increment from one sample to the next (the norm of its
// second difference, mm) from the departure to the landing increment (the sample τs + τd before the
// interception time, which falls on the first fine step after); `checked`: the samples measured.
double largest_step_change(const RunResult& run, int& checked) {
  const auto x = run.trace.column("command_x_mm"), y = run.trace.column("command_y_mm"),
             z = run.trace.column("command_z_mm");
  const auto& mc = run.scenario.plant.motion_controller;
  const double landing = *run.summary.interception_time - (mc.preparatory_delay + mc.sample_period);
  const auto& rows = run.trace.rows;
  double largest = 0.0;
  checked = 0;
  for (std::size_t i = 2; i < rows.size() && rows[i].time < landing - run.summary.fine_step; ++i, ++checked) {
    workcell::Vec3 change = workcell::Vec3::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t c = axis == 0 ? x : axis == 1 ? y : z;
      change[axis] = rows[i].values[c] - 2 * rows[i - 1].values[c] + rows[i - 2].values[c];
    }
    largest = std::max(largest, change.norm());
  }
  return largest;
}

TEST(PumaCell, AnApproachAccelerationLimitTakesTheDepartureSpikeAway) {
  // RT's peak τ1 is its departure, a step to V_r from rest (22.4 N·m); limited to 1000 mm/s² it
  // is 8.0 N·m, and the interception is where it was (productive space 982.0 mm either way).
  const auto rt = run_cell("thesis-rt-100");
  const auto limited = run_cell("thesis-rt-100", {"path.approach_acceleration_mm_s2=1000"});
  ASSERT_EQ(limited.summary.status, "ok") << limited.summary.reason;
  EXPECT_LT(limited.summary.torques->peak[0], 0.5 * rt.summary.torques->peak[0]);
  EXPECT_NEAR(*limited.summary.productive_space, *rt.summary.productive_space, 0.005 * *rt.summary.productive_space);
  // MT's departure spike goes too; its peak stays the meeting's, which the landing increment makes.
  const auto mt = run_cell("thesis-cell-100");
  const auto mt_limited = run_cell("thesis-cell-100", {"path.approach_acceleration_mm_s2=1000"});
  EXPECT_LT(departure_torque(mt_limited, 0.3), 0.5 * departure_torque(mt, 0.3));
  // The command's velocity changes by at most 1000 mm/s² · τs a sample until the landing increment.
  int checked = 0;
  EXPECT_LE(largest_step_change(limited, checked), 1000 * 0.0288 * 0.0288 + 1e-6);  // mm
  EXPECT_GT(checked, 50);
}

TEST(PumaCell, WithTheCellsErrorSourcesTheApproachAccelerationBoundsRtsReAiming) {
  // RT re-aims its ellipse every sample; with the belt's regulation and encoder (thesis-rt-100's
  // error sources) and the Kalman filter, the whole number of samples to the meeting changes now
  // and then and the aim moves by v_c·τs: the increment jumps (measured 2.04 mm from one sample to
  // the next). Bounded at 1000 mm/s², its changes stay within a·τs² = 0.83 mm, and the meeting is
  // where it was (productive space 982.0 mm both).
  const auto path = scenario_path("thesis-rt-100");
  const auto free = simulate(load_scenario(path, {"controller.belt_estimator=kalman"}));
  const auto bounded =
      simulate(load_scenario(path, {"controller.belt_estimator=kalman", "path.approach_acceleration_mm_s2=1000"}));
  ASSERT_EQ(bounded.summary.status, "ok") << bounded.summary.reason;
  int checked = 0;
  EXPECT_GT(largest_step_change(free, checked), 2.0);
  EXPECT_LE(largest_step_change(bounded, checked), 1000 * 0.0288 * 0.0288 + 1e-6);
  EXPECT_GT(checked, 50);
  EXPECT_NEAR(*bounded.summary.productive_space, *free.summary.productive_space, 1e-3);
}

TEST(PumaCell, DynamicArmTracksTheCycleWithinItsTorqueLimits) {
  const auto run = run_cell("thesis-cell-100", {"robot.arm=dynamic", "robot.controller_model=puma560",
                                                "robot.controller_tool_mm=[0, 0, 156.25]"});
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  const auto& tr = run.trace;
  const auto sat = tr.column("saturated_joints");
  for (const auto& r : tr.rows) EXPECT_EQ(r.values[sat], 0.0) << r.time;
  // The servos lag a little; synchronisation stays well inside a millimetre.
  EXPECT_LT(run.summary.sync_error->max, 1e-3);
}

TEST(PumaCell, UnreachableHomeIsRejectedWithTheKey) {
  try {
    load_scenario(scenario_path("thesis-cell-100"), {"robot.home_mm=[210, 1400, -50]"});
    FAIL() << "accepted an unreachable home";
  } catch (const workcell::config::Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot.home_mm"), std::string::npos) << e.what();
  }
}

}  // namespace
