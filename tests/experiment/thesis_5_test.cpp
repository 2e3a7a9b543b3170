#include "workcell/experiment/thesis_5.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tables.hpp"
using namespace workcell::experiment;

namespace {

using test::table;
using test::value;

TEST(Thesis5, TablesHoldTheThesisCasesWithTheirMeasuredResponses) {
  Thesis5Options o;
  o.belt_speeds = {100};
  const auto e = run_thesis_5(o);
  EXPECT_EQ(e.id, "thesis-5");
  const auto& tuning = table(e, "5-tuning");
  ASSERT_EQ(tuning.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(value(tuning.rows[0][1]), 1.25);  // the thesis's Ku beside ours
  EXPECT_GT(value(tuning.rows[0][2]), 0.3);
  const auto& r = table(e, "5-responses");
  ASSERT_EQ(r.rows.size(), 8u);
  // Columns: case, figure, v_c, thesis, offset, ripple, max, settling.
  const auto& open_loop = r.rows[0];
  const auto& p05 = r.rows[1];
  const auto& p125 = r.rows[3];
  const auto& pi_mt = r.rows[6];
  const auto& pi_rt = r.rows[7];
  EXPECT_EQ(std::get<std::string>(pi_mt[1].value), "5.6");
  for (const auto* pi : {&pi_mt, &pi_rt}) {
    EXPECT_LE(std::abs(value((*pi)[4])), 0.2);
    EXPECT_LE(value((*pi)[5]) / 2, 0.5);
  }
  EXPECT_GT(std::abs(value(open_loop[4])), 3 * std::abs(value(pi_mt[4])));
  EXPECT_GT(std::abs(value(p05[4])), 3 * std::abs(value(pi_mt[4])));  // P leaves an offset
  EXPECT_GT(value(p125[5]), 3 * value(pi_mt[5]));                     // above Ku it oscillates
  EXPECT_EQ(e.figures.size(), 3u);
  const auto j = to_json(e);
  EXPECT_EQ(j["experiment"], "thesis-5");
  EXPECT_EQ(j["tables"].size(), 2u);
}

}  // namespace
