#include "workcell/tuning/tuning.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/paths.hpp"
#include "workcell/config/reader.hpp"

using namespace workcell;

namespace {

sim::Scenario thesis(std::vector<std::string> o = {}) {
  return sim::load_scenario(workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml", o);
}

TEST(Tuning, ContinuousCycleFindsTheUltimateGainAndPeriod) {
  const auto r = tuning::tune_continuous_cycle(thesis());
  // The thesis's cell: Ku = 1.25, Pu = 0.4 s. The simulated loop has the same delays, so the same order.
  EXPECT_GT(r.ku, 0.5);
  EXPECT_LT(r.ku, 2.0);
  EXPECT_GT(r.pu, 0.2);
  EXPECT_LT(r.pu, 0.6);
  // Below Ku it settles, at Ku it does not (the definition the search used).
  const auto below = tuning::response(sim::simulate(tuning::with_gains(thesis(), {0.6 * r.ku, INFINITY, 0.0})));
  EXPECT_LT(below.growth, 1.0);
  // (5.9), (5.10).
  EXPECT_DOUBLE_EQ(r.pi.kc, 0.45 * r.ku);
  EXPECT_DOUBLE_EQ(r.pi.ti, r.pu / 1.2);
  EXPECT_DOUBLE_EQ(r.pid.kc, 0.6 * r.ku);
  EXPECT_DOUBLE_EQ(r.pid.ti, r.pu / 2);
  EXPECT_DOUBLE_EQ(r.pid.td, r.pu / 8);
  // The ZN PI closes the loop without an offset.
  const auto pi = sim::simulate(tuning::with_gains(thesis({"output.settling_time_s=1.5"}), r.pi));
  EXPECT_LT(std::abs(pi.summary.sync_error->mean), 0.2e-3);
}

TEST(Tuning, TrialAndErrorHalvesTheOscillatingGain) {
  const auto r = tuning::tune_trial_and_error(thesis());
  EXPECT_DOUBLE_EQ(r.chosen.kc, r.oscillating_kc / 2);
  EXPECT_TRUE(std::isfinite(r.chosen.ti));
  EXPECT_GE(r.chosen.td, 0.0);
}

TEST(Tuning, AStoppedBeltIsRefusedBeforeAnyRun) {
  for (const auto& o : std::vector<std::vector<std::string>>{
           {"conveyor.speed_mm_s=0"}, {"conveyor.profile=steps", "conveyor.steps=[{time_s = 0, speed_mm_s = 0}]"}}) {
    try {
      tuning::tune_continuous_cycle(thesis(o));
      FAIL() << "tuned on a stopped belt";
    } catch (const config::Error& e) {
      ASSERT_EQ(e.issues().size(), 1u);
      EXPECT_EQ(e.issues()[0].key, "conveyor.speed_mm_s");
      EXPECT_THAT(e.what(), ::testing::HasSubstr("a belt that never runs brings no part to follow"));
    }
  }
  // A belt that starts later is not stopped.
  EXPECT_NO_THROW(tuning::with_gains(
      thesis({"conveyor.speed_mm_s=0", "conveyor.profile=steps", "conveyor.steps=[{time_s = 1, speed_mm_s = 100}]"}),
      {0.5, INFINITY, 0.0}));
}

TEST(Tuning, ACycleThatNeverSynchronisesIsNamedNotBlamedOnTheGain) {
  // Refused (appendix D: the robot cannot catch the part): the first trial says so.
  try {
    tuning::tune_trial_and_error(
        thesis({"path.robot_speed_mm_s=60", "conveyor.speed_mm_s=150", "robot.home_mm=[210, 420, 250]"}));
    FAIL() << "tuned a refused cycle";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the cycle never synchronised with the part (status refused: "));
    EXPECT_THAT(e.what(), ::testing::Not(::testing::HasSubstr("Kc")));
  }
}

using TuningCli = test::CliTest;

TEST_F(TuningCli, AStoppedBeltIsInvalidInput) {
  const auto r = run(std::string("tune ") + workcell::test::source_dir() +
                     "/scenarios/thesis-cell-100.toml --set conveyor.speed_mm_s=0 --json");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("conveyor.speed_mm_s: tuning closes the feedback loop"));
  EXPECT_EQ(r.out, "");
}

TEST_F(TuningCli, PrintsTheJsonTheIssueNames) {
  const auto r = run(std::string("tune ") + workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ku"].is_number());
  EXPECT_TRUE(j["pu_s"].is_number());
  EXPECT_TRUE(j["pi"]["kc"].is_number());
  EXPECT_TRUE(j["pi"]["ti_s"].is_number());
  for (const char* k : {"kc", "ti_s", "td_s"}) EXPECT_TRUE(j["pid"][k].is_number()) << k;
}

}  // namespace
