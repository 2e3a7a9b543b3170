// A belt that runs backwards (a `steps` profile with a negative speed): the controller follows the
// part by the encoder's counts, so a reversal before the part is met changes nothing, and one while
// the robot follows the part ends the cycle with a reason instead of an "ok" with a large error.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "test_scenarios.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell::sim;
using ::testing::HasSubstr;

namespace {

RunResult with_steps(const std::string& steps) {
  return simulate(test_support::ideal_cell(100, 200, {"conveyor.profile=steps", "conveyor.steps=" + steps}));
}

TEST(BeltReversal, BeforeThePartIsSeenTheCycleIsAsUsual) {
  // Backwards for a second before the part reaches the detector (at 1.5 s forward): it arrives
  // a second later and 50 mm further back, then the cycle runs as on a steady belt.
  const auto steady = simulate(test_support::ideal_cell(100));
  const auto run = with_steps("[{time_s = 0.5, speed_mm_s = -50}, {time_s = 1.5, speed_mm_s = 100}]");
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  ASSERT_TRUE(run.summary.detect_time && steady.summary.detect_time);
  EXPECT_NEAR(*run.summary.detect_time - *steady.summary.detect_time, 1.5, 0.01);
  EXPECT_NEAR(run.summary.sync_error->max, steady.summary.sync_error->max, 0.1e-3);
}

TEST(BeltReversal, WhileFollowingThePartTheCycleIsAbortedWithTheReason) {
  const auto steady = simulate(test_support::ideal_cell(100));
  ASSERT_TRUE(steady.summary.sync_start_time);
  const double reverse_at = *steady.summary.sync_start_time + 1.0;
  const auto run = with_steps(fmt::format("[{{time_s = {}, speed_mm_s = -100}}]", reverse_at));
  EXPECT_EQ(run.summary.status, "aborted");
  EXPECT_THAT(run.summary.reason, HasSubstr("the belt ran backwards (-"));
  EXPECT_THAT(run.summary.reason, HasSubstr("the robot stopped following it and went back"));
  // It gave up within a few samples of the reversal, and the robot came back home.
  const auto& rows = run.trace.rows;
  const auto first_return =
      std::find_if(rows.begin(), rows.end(), [](const Trace::Row& r) { return std::string_view(r.phase) == "return"; });
  ASSERT_NE(first_return, rows.end());
  EXPECT_GT(first_return->time, reverse_at);
  EXPECT_LT(first_return->time, reverse_at + 0.2);
  EXPECT_EQ(std::string_view(rows.back().phase), "aborted");
  const auto& home = run.scenario.controller.cycle.home;
  const auto x = run.trace.column("effector_x_mm");
  EXPECT_NEAR(rows.back().values[x], home.x() * 1e3, 0.5);
}

}  // namespace
