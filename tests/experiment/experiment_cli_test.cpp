// `workcell experiment` as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli.hpp"

using ::testing::HasSubstr;
using workcell::test::slurp;

namespace {

class ExperimentCli : public workcell::test::CliTest {
 protected:
  static nlohmann::json without_measured(nlohmann::json j) {
    j.erase("measured");
    return j;
  }
};

// The whole experiment takes seconds: one test runs it twice (text, then JSON) and checks both.
TEST_F(ExperimentCli, PrintsTablesWritesDataAndReportAndRepeatsItself) {
  const auto text = run("experiment thesis-4.4 --out " + (dir_ / "a").string());
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* s : {"Table 4.1:", "Table 4.2:", "Table 4.3:", "Table 4.23:", "7.7–12.1 %", "-260", "830",
                        "Measured on this machine", "wrote "})
    EXPECT_THAT(text.out, HasSubstr(s)) << s;

  const auto a = nlohmann::json::parse(slurp(dir_ / "a" / "experiment.json"));
  EXPECT_EQ(a["experiment"], "thesis-4.4");
  std::vector<std::string> ids;
  for (const auto& t : a["tables"]) {
    ids.push_back(t["id"]);
    for (const auto& r : t["rows"]) EXPECT_EQ(r.size(), t["columns"].size()) << t["id"];
  }
  EXPECT_THAT(ids, ::testing::IsSupersetOf({"4.1", "4.1-xvo", "4.2", "4.3", "peak-torques", "sync", "4.23"}));
  EXPECT_EQ(a["measured"]["tables"][0]["id"], "4.3.2.1.1");
  EXPECT_GE(a["figures"].size(), 15u);
  const auto html = slurp(dir_ / "a" / "report.html");
  EXPECT_THAT(html, HasSubstr("<svg"));
  EXPECT_THAT(html, HasSubstr("Fig. 4.23"));
  EXPECT_THAT(html, HasSubstr("Table 4.3: Joint-1 torque transient"));

  // --json prints the file's content; a second run gives the same tables (timings aside).
  const auto json = run("experiment thesis-4.4 --json --out " + (dir_ / "b").string());
  ASSERT_EQ(json.status, 0) << json.err;
  const auto printed = nlohmann::json::parse(json.out);
  EXPECT_EQ(printed, nlohmann::json::parse(slurp(dir_ / "b" / "experiment.json")));
  EXPECT_EQ(without_measured(printed), without_measured(a));
}

TEST_F(ExperimentCli, UnknownExperimentIsRefused) {
  const auto r = run("experiment thesis-9");
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("thesis-9"));
}

}  // namespace
