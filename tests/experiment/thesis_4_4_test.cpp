// `thesis-4.4` on a reduced speed grid: the thesis's tables, the claims of 4.4, determinism.
#include "workcell/experiment/thesis_4_4.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "support/paths.hpp"
#include "workcell/planning/reduced_torque.hpp"
#include "workcell/sim/scenario.hpp"

using namespace workcell::experiment;
using ::testing::HasSubstr;

namespace {

Thesis44Options reduced() {
  Thesis44Options o;
  o.grid_robot_speeds = {200, 300};
  o.grid_belt_speeds = {100};
  o.fig_4_22_pairs = {{200, 100}};
  o.timing = {200, 3, 4};
  return o;
}

class Thesis44 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { experiment_ = new Experiment(run_thesis_4_4(reduced())); }
  static void TearDownTestSuite() { delete experiment_; }

  static const Table& table(const std::string& id) {
    const auto& ts = experiment_->tables;
    const auto it = std::find_if(ts.begin(), ts.end(), [&](const Table& t) { return t.id == id; });
    if (it == ts.end()) throw std::out_of_range("no table " + id);
    return *it;
  }
  static std::size_t column(const Table& t, const std::string& name, std::size_t nth = 0) {
    for (std::size_t i = 0; i < t.columns.size(); ++i)
      if (t.columns[i] == name && nth-- == 0) return i;
    throw std::out_of_range("no column " + name);
  }
  static double num(const Cell& c) { return std::get<double>(c.value); }
  static std::string str(const Cell& c) { return std::get<std::string>(c.value); }
  // The rows of `t` at belt speed v (column "v_c (mm/s)") with model and s as given (s < 0: MT).
  static const std::vector<Cell>& row(const Table& t, double v, double s) {
    const auto cv = column(t, "v_c (mm/s)"), cs = column(t, "s (mm)");
    for (const auto& r : t.rows)
      if (num(r[cv]) == v && (s < 0 ? !std::holds_alternative<double>(r[cs].value)
                                    : std::holds_alternative<double>(r[cs].value) && num(r[cs]) == s))
        return r;
    throw std::out_of_range("no row");
  }

  static Experiment* experiment_;
};
Experiment* Thesis44::experiment_ = nullptr;

const double leads[] = {0, 5, 10, 15, 25, 50};

// Each TEST is its own process under ctest, and each runs the reduced experiment once: few, broad
// tests. Two runs giving the same tables is tested through the CLI (tests/experiment/experiment_cli_test.cpp).
TEST_F(Thesis44, Table41HasTheThesisRangesBesideOurErrorsAndTheXvoError) {
  const auto& t = table("4.1");
  ASSERT_EQ(t.rows.size(), 10u);  // 1 + 2 + 3 + 4 segments
  const auto thesis = column(t, "thesis RMS error"), ours = column(t, "RMS error here (%)");
  EXPECT_EQ(str(t.rows[0][thesis]), "7.7–12.1 %");
  EXPECT_EQ(str(t.rows[4][column(t, "thesis θ range")]), "25–70°");
  EXPECT_EQ(str(t.rows[9][thesis]), "0.33–0.34 %");
  // One segment is poor, three and four are within 2 % everywhere, as the thesis found.
  EXPECT_GT(num(t.rows[0][ours]), 2.0);
  for (std::size_t i = 3; i < 10; ++i) EXPECT_LT(num(t.rows[i][ours]), 2.0) << i;

  // The linearised solver's x_vo error is reported, and falls with n_s under the design condition.
  const auto& x = table("4.1-xvo");
  ASSERT_EQ(x.rows.size(), 16u);
  const auto cell = column(x, "cell"), n = column(x, "n_s"), diff = column(x, "difference (mm)");
  for (double v : {100.0, 150.0}) {
    auto error = [&](const std::string& which, int segments) {
      for (const auto& r : x.rows)
        if (num(r[0]) == v && str(r[cell]) == which && num(r[n]) == segments) return std::abs(num(r[diff]));
      throw std::out_of_range("no row");
    };
    // y_mo = |z_mo|: only the linearisation of E is left, and more segments make it smaller.
    EXPECT_LT(error("y_mo = |z_mo|", 2), error("y_mo = |z_mo|", 1)) << v;
    EXPECT_LT(error("y_mo = |z_mo|", 3), error("y_mo = |z_mo|", 1)) << v;
    EXPECT_LT(error("y_mo = |z_mo|", 3), 3.0) << v;
    // The thesis cell breaks the design condition: an error of millimetres whatever n_s.
    for (int s = 1; s <= 4; ++s) EXPECT_GT(error("thesis cell", s), 1.0) << v << " " << s;
  }
}

TEST_F(Thesis44, Tables42And43HaveTheThesisRowsAndShowWhatTheThesisClaims) {
  const auto& t = table("4.2");
  const auto graph = column(t, "graph"), thesis = column(t, "thesis d_p (mm)"), dp = column(t, "d_p (mm)");
  const std::pair<const char*, double> expected[] = {{"14a", 830}, {"14b", 910}, {"14c", 890}, {"14d", 870},
                                                     {"15a", 830}, {"15b", 790}, {"15c", 750}, {"15d", 710}};
  for (const auto& [g, value] : expected) {
    const auto it = std::find_if(t.rows.begin(), t.rows.end(), [&](const auto& r) {
      return std::holds_alternative<std::string>(r[graph].value) && str(r[graph]) == g;
    });
    ASSERT_NE(it, t.rows.end()) << g;
    EXPECT_EQ(num((*it)[thesis]), value) << g;
  }
  // (4.61): MT has the larger productive space, and RT's shrinks as s grows.
  for (double v : {100.0, 150.0}) {
    double previous = num(row(t, v, -1)[dp]);
    for (double s : leads) {
      const double here = num(row(t, v, s)[dp]);
      EXPECT_LT(here, previous) << v << " " << s;
      EXPECT_GT(num(row(t, v, s)[column(t, "Δd_s = MT − RT (mm)")]), 0.0) << v << " " << s;
      previous = here;
    }
  }

  // Table 4.3: RT's joint-1 transient is below MT's, falls from s = 0 to 15 mm, then levels off.
  const auto& q = table("4.3");
  ASSERT_EQ(q.rows.size(), 7u);
  const double thesis_nm[] = {-260, -120, -95, -70, -65, -65, -65}, thesis_pct[] = {100, 46, 37, 26, 25, 25, 25};
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(num(q.rows[i][column(q, "thesis τ1 (N·m)")]), thesis_nm[i]) << i;
    EXPECT_EQ(num(q.rows[i][column(q, "thesis % of MT")]), thesis_pct[i]) << i;
  }
  for (const char* speed : {"τ1, 100 mm/s (N·m)", "τ1, 150 mm/s (N·m)"}) {
    const auto c = column(q, speed);
    auto tau = [&](std::size_t i) { return std::abs(num(q.rows[i][c])); };
    const double mt = tau(0), s0 = tau(1), s15 = tau(4);
    for (std::size_t i = 1; i < 7; ++i) EXPECT_LT(tau(i), mt) << speed << " row " << i;
    EXPECT_LT(s15, 0.8 * s0) << speed;
    EXPECT_LT(s15, 0.5 * mt) << speed;
    // Levelling off: beyond s = 15 mm it changes by less than it fell from s = 0 to 15 mm.
    const double lo = std::min({tau(4), tau(5), tau(6)}), hi = std::max({tau(4), tau(5), tau(6)});
    EXPECT_LT(hi - lo, s0 - s15) << speed;
  }
}

TEST_F(Thesis44, OtherTablesFiguresAndTheMeasuredSegmentBudget) {
  const auto& peaks = table("peak-torques");
  const auto& sync = table("sync");
  ASSERT_EQ(peaks.rows.size(), 14u);
  ASSERT_EQ(sync.rows.size(), 14u);
  for (const auto& r : peaks.rows) EXPECT_GT(num(r[column(peaks, "joint 2")]), 20.0);  // the arm's weight
  for (const auto& r : sync.rows) {
    EXPECT_EQ(str(r[column(sync, "status")]), "ok");
    EXPECT_LT(num(r[column(sync, "max |e|")]), 3.0);
  }
  const auto& solvers = table("solvers");
  ASSERT_EQ(solvers.rows.size(), 12u);
  for (const auto& r : solvers.rows) EXPECT_TRUE(std::holds_alternative<double>(r[2].value));
  // The speed grid follows the options; on the ideal plant RT synchronises to under a micrometre.
  const auto& grid = table("4.23");
  ASSERT_EQ(grid.rows.size(), 2u);
  EXPECT_EQ(num(grid.rows[1][column(grid, "V_r/v_c")]), 3.0);
  EXPECT_LT(num(grid.rows[0][column(grid, "max |e| (µm)")]), 1.0);

  std::vector<std::string> titles;
  for (const auto& f : experiment_->figures) titles.push_back(f.title);
  for (const char* id : {"Fig. 4.9:", "Fig. 4.14a:", "Fig. 4.14d:", "Fig. 4.15a:", "Fig. 4.16a:", "Fig. 4.16b:",
                         "Fig. 4.17a:", "Fig. 4.17b–g:", "Fig. 4.22:", "Fig. 4.23:", "Fig. 4.23b:"}) {
    EXPECT_TRUE(std::any_of(titles.begin(), titles.end(), [&](const auto& s) { return s.rfind(id, 0) == 0; })) << id;
  }
  for (const auto& f : experiment_->figures)
    for (const auto& s : f.series) EXPECT_FALSE(s.x.empty()) << f.title << " / " << s.title;

  ASSERT_EQ(experiment_->measured.size(), 1u);
  const auto& t = experiment_->measured[0];
  EXPECT_EQ(t.id, "4.3.2.1.1");
  EXPECT_THAT(t.title, HasSubstr("measured on this machine"));
  const auto here = column(t, "here");
  auto value = [&](const std::string& quantity) {
    for (const auto& r : t.rows)
      if (str(r[0]).rfind(quantity, 0) == 0) return num(r[here]);
    throw std::out_of_range(quantity);
  };
  EXPECT_GT(value("one linearised solve, 4 segments"), value("one linearised solve, 1 segment"));
  EXPECT_GT(value("t_seg"), 0.0);
  EXPECT_GE(value("n_s"), 3.0);  // today's machine affords at least the thesis's three segments
  EXPECT_NEAR(value("τs"), 28800.0, 1e-6);
}

TEST(SegmentBudget, IsTheThesissFormula) {
  // 4.3.2.1.1: n_s·t_seg + t_io + t_tr + t_co = τs.
  EXPECT_DOUBLE_EQ(segment_budget(28.8, 0.5, 0.3, 1.0, 0.9), 30.0);
  EXPECT_DOUBLE_EQ(segment_budget(28.8e-3, 0, 0, 0, 1.11e-3 / 3), 28.8 / 0.37);
}

TEST(FirstInterceptionProblem, IsWhatTheModelSolved) {
  const auto scenario = workcell::sim::load_scenario(workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml",
                                                     {"path.model=reduced-torque", "path.lead_mm=10"});
  const auto run = workcell::sim::simulate(scenario);
  ASSERT_EQ(run.summary.status, "ok") << run.summary.reason;
  const auto p = first_interception_problem(run);
  const auto x_vo = workcell::planning::solve_virtual_interception_exact(p).x_vo;
  ASSERT_TRUE(x_vo);
  double reported = 0;
  for (const auto& [k, v] : run.summary.model_parameters)
    if (k == "x_vo_exact_mm") reported = v;
  // The trace holds the true part; the model saw it through the 0.1 mm belt encoder.
  EXPECT_NEAR(*x_vo * 1e3, reported, 0.5);
  EXPECT_DOUBLE_EQ(p.beta, std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(p.robot_speed, 0.2);
}

TEST(FirstInterceptionProblem, RefusedRunHasNone) {
  const auto scenario =
      workcell::sim::load_scenario(workcell::test::source_dir() + "/scenarios/slow-robot-refused.toml");
  const auto run = workcell::sim::simulate(scenario);
  EXPECT_THROW(first_interception_problem(run), std::invalid_argument);
}

}  // namespace
