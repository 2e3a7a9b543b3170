// One robot on a line against appendix J's cycle rate (`workcell design`, docs/design.md): the
// spacing below which the design says the robot misses parts is where the simulated line starts
// missing them, within 2 % (the tolerance; docs/line.md has the bisected figures).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/paths.hpp"
#include "workcell/design/cell.hpp"
#include "workcell/design/cycle_rate.hpp"
#include "workcell/line/line_simulation.hpp"

namespace workcell::line {
namespace {

namespace fs = std::filesystem;

class DesignRate : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("workcell-line-rate-" + std::to_string(GetParam()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ifstream cell(test::source_dir() + "/scenarios/thesis-cell-100.toml");
    std::ofstream(dir_ / "cell.toml") << cell.rdbuf() << "\n[supervisor]\nscheme = " << GetParam() << "\n";
    std::ofstream(dir_ / "line.toml") << "[line]\ncell = \"cell.toml\"\nbelt_length_mm = 2000.0\n"
                                         "[line.stream]\nkind = \"fixed\"\nparts = 4\nspacing_mm = 1000.0\n"
                                         "[[line.robot]]\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  int missed_at(double spacing) const {
    const auto line = load_line_scenario(dir_ / "line.toml", {"line.stream.spacing_mm=" + std::to_string(spacing)});
    int missed = 0;
    for (const auto& p : simulate_line(line).parts) missed += p.outcome == Outcome::missed;
    return missed;
  }
  fs::path dir_;
};

TEST_P(DesignRate, TheLineStartsMissingPartsWithin2PercentOfDesignsSpacing) {
  const auto rate = design::scheme_rate(design::load_cell(dir_ / "cell.toml"), static_cast<design::Scheme>(GetParam()));
  const double spacing_mm = rate.min_spacing * 1e3;
  ASSERT_GT(spacing_mm, 1000);
  EXPECT_EQ(missed_at(1.02 * spacing_mm), 0);
  EXPECT_GT(missed_at(0.98 * spacing_mm), 0);
}

INSTANTIATE_TEST_SUITE_P(Schemes, DesignRate, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace workcell::line
