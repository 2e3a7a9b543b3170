#include "workcell/report/line_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/paths.hpp"
#include "workcell/line/output.hpp"

namespace workcell::report {
namespace {

// The total length of a series' spans on row y.
double span_total(const Series& s, double y) {
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < s.x.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.x[i + 1]) && s.y[i] == y) total += s.x[i + 1] - s.x[i];
  return total;
}

class LineReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = new line::LineResult(line::simulate_line(line::load_line_scenario(
        test::source_dir() + "/scenarios/line-two-robots-balanced.toml", {"line.stream.parts=10"})));
  }
  static void TearDownTestSuite() { delete result_; }
  static line::LineResult* result_;
};
line::LineResult* LineReport::result_ = nullptr;

// Each robot's row adds up to its figures in summary.json: moving + synchronised + returning is
// its busy time, synchronised its synchronised time, and with idle the whole line.
TEST_F(LineReport, TheGanttRowsAddUpToEachRobotsFigures) {
  const auto& r = *result_;
  const auto f = line_gantt_figure(r, r.parts);
  ASSERT_EQ(f.series.size(), 4u);
  ASSERT_EQ(f.y_categories, (std::vector<std::string>{"upstream", "downstream"}));
  for (std::size_t k = 0; k < r.robots.size(); ++k) {
    const double y = static_cast<double>(k);
    const auto& figures = r.robots[k];
    ASSERT_GT(figures.parts_served, 0) << k;
    const double moving = span_total(f.series[0], y), synchronised = span_total(f.series[1], y),
                 returning = span_total(f.series[2], y), idle = span_total(f.series[3], y);
    EXPECT_NEAR(moving + synchronised + returning, figures.busy, 1e-9) << k;
    EXPECT_NEAR(synchronised, figures.synchronised, 1e-9) << k;
    EXPECT_NEAR(returning, figures.returning, 1e-9) << k;
    EXPECT_NEAR(figures.busy + idle, r.duration, 1e-9) << k;
  }
}

// A part's line ends where it left the queue: a served part in its robot's window, a missed one
// past the last window's end.
TEST_F(LineReport, EachPartsBeltLineEndsWhereItLeftTheQueue) {
  const auto& r = *result_;
  const auto f = line_belt_figure(r, r.parts);
  // Served, missed, rejected, then each robot's window: its start and end in mm, across the chart.
  ASSERT_EQ(f.series.size(), 3 + r.scenario.robots.size());
  for (std::size_t k = 0; k < r.scenario.robots.size(); ++k) {
    const auto& window = f.series[3 + k];
    ASSERT_EQ(window.y.size(), 6u);
    EXPECT_DOUBLE_EQ(window.y[0] * 1e-3, r.scenario.robots[k].window_start());
    EXPECT_DOUBLE_EQ(window.y[3] * 1e-3, r.scenario.robots[k].window_end());
    EXPECT_GE(window.x[4], r.parts.back().left_queue);
  }
  std::size_t at[3] = {0, 0, 0};
  for (const auto& p : r.parts) {
    const auto o = static_cast<std::size_t>(p.outcome);
    const auto& s = f.series[o];
    ASSERT_LT(at[o] + 2, s.x.size() + 1);
    EXPECT_DOUBLE_EQ(s.x[at[o] + 1], p.left_queue) << p.part.id;
    const double end_m = s.y[at[o] + 1] * 1e-3;
    if (p.outcome == line::Outcome::served) {
      const auto& robot = r.scenario.robots[static_cast<std::size_t>(*p.robot)];
      // The effector leaves it at the window's end plus the return command's delay (a few mm).
      EXPECT_GE(end_m, robot.window_start()) << p.part.id;
      EXPECT_LE(end_m, robot.window_end() + 0.01) << p.part.id;
    } else if (p.outcome == line::Outcome::missed) {
      EXPECT_GE(end_m, r.scenario.robots.back().window_end()) << p.part.id;
    }
    at[o] += 3;
  }
  EXPECT_GT(at[static_cast<std::size_t>(line::Outcome::missed)], 0u);
}

TEST_F(LineReport, ThePageHoldsBothChartsAndSaysWhenItShowsOnlyTheFirstParts) {
  const auto& r = *result_;
  const auto summary = line::line_summary_json(r);
  const auto page = line_report_html(r, std::span(r.parts).first(4), summary);
  EXPECT_NE(page.find("Robots (Gantt chart)"), std::string::npos);
  EXPECT_NE(page.find("Parts along the belt"), std::string::npos);
  EXPECT_NE(page.find("The charts show the first 4 parts."), std::string::npos);
  EXPECT_EQ(line_report_html(r, r.parts, summary).find("The charts show the first"), std::string::npos);
}

}  // namespace
}  // namespace workcell::report
