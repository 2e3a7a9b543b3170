// `thesis-I`: appendix I.6's quasi-static experiment beside Tables I.1 and I.2.
#include "workcell/experiment/thesis_i.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tables.hpp"

using namespace workcell::experiment;

namespace {

using test::table;
using test::value;

TEST(ThesisI, BeatsTheThesisDetectionErrorsWithItsCameraResolution) {
  const auto e = run_thesis_i();
  EXPECT_EQ(e.id, "thesis-I");
  ASSERT_NE(find("thesis-I"), nullptr);
  const auto& summary = table(e, "I-summary");
  ASSERT_EQ(summary.rows.size(), 2u);
  // Columns: drift, thesis, aim, here average, here largest, refused.
  EXPECT_DOUBLE_EQ(value(summary.rows[0][1]), 1.6);
  EXPECT_DOUBLE_EQ(value(summary.rows[1][1]), 0.45);
  EXPECT_LE(value(summary.rows[0][3]), 0.5);
  EXPECT_LE(value(summary.rows[1][3]), 0.2);
  EXPECT_GT(value(summary.rows[0][3]), 0.0);  // the pixels fall anywhere on the part: not a perfect score
  EXPECT_EQ(value(summary.rows[0][5]), 0);
  EXPECT_EQ(value(summary.rows[1][5]), 0);
}

TEST(ThesisI, TablesHoldEveryTrialBesideTheThesissNumbers) {
  const auto e = run_thesis_i();
  const auto& position = table(e, "I.1");
  const auto& orientation = table(e, "I.2");
  ASSERT_EQ(position.rows.size(), 3u * 6 + 1);
  ASSERT_EQ(orientation.rows.size(), 3u * 7 + 1);
  // Trial 1, 6 mm: the thesis detected (7.594, 7.367); ours within a pixel (0.5 mm) of the truth.
  EXPECT_DOUBLE_EQ(value(position.rows[0][3]), 7.594);
  EXPECT_NEAR(value(position.rows[0][7]), 6, 0.5);
  EXPECT_NEAR(value(position.rows[0][8]), 6, 0.5);
  // The thesis's printed averages, 1.620 mm and 1.690 mm, and 0.45°.
  EXPECT_DOUBLE_EQ(value(position.rows.back()[5]), 1.620);
  EXPECT_DOUBLE_EQ(value(orientation.rows.back()[3]), 0.45);
  // Negative orientation drifts are detected negative (the arccos of (I.23) would lose the sign).
  for (const auto& row : orientation.rows) {
    if (std::holds_alternative<double>(row[1].value) && value(row[1]) < 0) {
      EXPECT_LT(value(row[4]), 0);
    }
  }
}

}  // namespace
