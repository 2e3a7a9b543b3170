// Bounded runs: the trace thinned past output.trace_rows, and runs too large refused up front.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_scenarios.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell::sim;
using ::testing::HasSubstr;
using workcell::sim::test_support::scenario_path;

namespace {

std::string refusal(const std::vector<std::string>& overrides) {
  try {
    load_scenario(scenario_path("thesis-cell-100"), overrides);
  } catch (const workcell::config::Error& e) {
    return e.what();
  }
  return {};
}

TEST(TraceThinning, KeepsEveryStrideThSampleAndTheSameSummary) {
  const auto full = simulate(load_scenario(scenario_path("thesis-cell-100")));
  const auto thin = simulate(load_scenario(scenario_path("thesis-cell-100"), {"output.trace_rows=64"}));
  ASSERT_EQ(full.trace.sample_stride, 1);
  const auto samples = static_cast<std::int64_t>(full.trace.rows.size());
  // The smallest power of two that fits the samples in 64 rows.
  std::int64_t stride = 1;
  while ((samples + stride - 1) / stride > 64) stride *= 2;
  EXPECT_EQ(thin.trace.sample_stride, stride);
  ASSERT_EQ(static_cast<std::int64_t>(thin.trace.rows.size()), (samples + stride - 1) / stride);
  ASSERT_EQ(thin.trace.columns, full.trace.columns);  // the thesis torques included
  for (std::size_t i = 0; i < thin.trace.rows.size(); ++i) {
    const auto& row = full.trace.rows[i * static_cast<std::size_t>(stride)];
    EXPECT_EQ(thin.trace.rows[i].time, row.time) << i;
    EXPECT_EQ(thin.trace.rows[i].values, row.values) << i;
  }
  // The statistics are of every sample, not of the rows kept.
  ASSERT_TRUE(thin.summary.sync_error && full.summary.sync_error);
  EXPECT_EQ(thin.summary.sync_error->samples, full.summary.sync_error->samples);
  EXPECT_EQ(thin.summary.sync_error->max, full.summary.sync_error->max);
  EXPECT_EQ(thin.summary.sync_error->rms, full.summary.sync_error->rms);
  ASSERT_TRUE(thin.summary.torques && full.summary.torques);
  EXPECT_EQ(thin.summary.torques->peak, full.summary.torques->peak);
  EXPECT_EQ(thin.summary.torques->joint1_transient, full.summary.torques->joint1_transient);
  EXPECT_EQ(thin.summary.status, full.summary.status);
}

TEST(TraceThinning, ARunShorterThanTheLimitKeepsEverySample) {
  const auto run = simulate(load_scenario(scenario_path("thesis-cell-100")));
  EXPECT_EQ(run.trace.sample_stride, 1);
  EXPECT_LT(run.trace.rows.size(), 32768u);
  EXPECT_NEAR(run.trace.rows[1].time - run.trace.rows[0].time, 0.0288, 1e-12);
}

TEST(RunSize, EstimateCountsTheFineStepsAndSamples) {
  const auto s = load_scenario(scenario_path("thesis-cell-100"), {"simulation.max_time_s=3600"});
  const auto size = estimate_run_size(s);
  EXPECT_NEAR(size.fine_step, 0.0288 / 29, 1e-15);
  EXPECT_EQ(size.fine_steps, 3'625'001);  // ⌈3600 s / 0.993 ms⌉ + 1
  EXPECT_EQ(size.samples, 125'001);
  EXPECT_LT(size.memory_mb, 100);
}

TEST(RunSize, AnAbsurdRunIsRefusedWithItsEstimate) {
  const auto e = refusal({"simulation.max_time_s=3600", "motion_controller.fine_step_ms=0.01"});
  EXPECT_THAT(e, HasSubstr("--set simulation.max_time_s: the run may take up to 360000001 fine steps (max_time_s = "
                           "3600 s over a fine step of 0.01 ms) and 125001 samples"));
  EXPECT_THAT(e, HasSubstr("more than simulation.max_fine_steps = 10000000"));
  // Allowed by the key, it is still refused for its memory when it has too many samples.
  const auto memory = refusal({"simulation.max_time_s=3600", "controller.sample_period_ms=0.1",
                               "controller.total_delay_ms=67.4", "simulation.max_fine_steps=100000000"});
  EXPECT_THAT(memory, HasSubstr("and 36000001 samples, about 2462 MB: more than simulation.max_memory_mb = 256"));
  EXPECT_EQ(refusal({"simulation.max_time_s=3600", "motion_controller.fine_step_ms=0.01",
                     "simulation.max_fine_steps=400000000"}),
            "");
}

TEST(RunSize, TheRefusalNamesTheFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path() / "workcell-run-size-test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "long.toml";
  {
    std::ifstream in(scenario_path("thesis-cell-100"));
    std::ofstream out(file);
    out << in.rdbuf() << "\n[simulation]\nmax_time_s = 3600\n";
  }
  try {
    load_scenario(file, {"motion_controller.fine_step_ms=0.01"});
    FAIL() << "accepted";
  } catch (const workcell::config::Error& e) {
    EXPECT_EQ(e.issues().at(0).source, file.string());
    std::ifstream in(file);
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    EXPECT_EQ(e.issues().at(0).line, std::count(text.begin(), text.end(), '\n'));  // the last line
    EXPECT_EQ(e.issues().at(0).key, "simulation.max_time_s");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
