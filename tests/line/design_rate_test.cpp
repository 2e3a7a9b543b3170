// One robot on a line against appendix J's cycle rate (`workcell design`, docs/design.md): the
// spacing below which the design says the robot misses parts is where the simulated line starts
// missing them, within 2 % (the tolerance; docs/line.md has the bisected figures).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "support/paths.hpp"
#include "workcell/design/cell.hpp"
#include "workcell/design/cycle_rate.hpp"
#include "workcell/line/line_simulation.hpp"

namespace workcell::line {
namespace {

namespace fs = std::filesystem;

// A cell (a scenario in scenarios/) and a scheme.
using CellScheme = std::tuple<const char*, int>;

class DesignRate : public ::testing::TestWithParam<CellScheme> {
 protected:
  void SetUp() override {
    const auto [file, scheme] = GetParam();
    dir_ = fs::temp_directory_path() / fmt::format("workcell-line-rate-{}-{}", file, scheme);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ifstream cell(test::source_dir() + "/scenarios/" + file + ".toml");
    std::ofstream(dir_ / "cell.toml") << cell.rdbuf() << "\n[supervisor]\nscheme = " << scheme << "\n";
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
  const auto rate =
      design::scheme_rate(design::load_cell(dir_ / "cell.toml"), static_cast<design::Scheme>(std::get<1>(GetParam())));
  const double spacing_mm = rate.min_spacing * 1e3;
  ASSERT_GT(spacing_mm, 1000);
  EXPECT_EQ(missed_at(1.02 * spacing_mm), 0);
  EXPECT_GT(missed_at(0.98 * spacing_mm), 0);
}

// The thesis cell at 100 and 150 mm/s, with the belt as fast as the robot (200 mm/s), and with
// the camera locating the part.
INSTANTIATE_TEST_SUITE_P(Cells, DesignRate,
                         ::testing::Combine(::testing::Values("thesis-cell-100", "thesis-cell-150", "equal-speeds",
                                                              "thesis-cell-camera"),
                                            ::testing::Values(1, 2, 3)),
                         [](const auto& param_info) {
                           auto name =
                               fmt::format("{}_scheme{}", std::get<0>(param_info.param), std::get<1>(param_info.param));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace workcell::line
