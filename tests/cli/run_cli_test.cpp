// workcell run as a user meets it: the controller released in real time against the simulated cell
// stepped in real time, with the same results as simulate and the runtime's statistics beside them.
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/paths.hpp"

namespace workcell::test {
namespace {

class RunCli : public CliTest {};

TEST_F(RunCli, RealTimeRunGivesTheSimulatedResultsAndTheRuntimeStatistics) {
  // The simulated plant is the clock of its world: however late a wake-up, the trace and summary
  // are those of simulate.
  const auto rt = run("run " + workcell::test::source_dir() + "/scenarios/thesis-cell-feedback.toml --quiet --out " +
                      dir_.string() + "/rt");
  ASSERT_EQ(rt.status, 0) << rt.err;
  const auto sim = run("simulate " + workcell::test::source_dir() +
                       "/scenarios/thesis-cell-feedback.toml --quiet --out " + dir_.string() + "/sim");
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_EQ(slurp(dir_ / "rt/summary.json"), slurp(dir_ / "sim/summary.json"));
  EXPECT_EQ(slurp(dir_ / "rt/trace.csv"), slurp(dir_ / "sim/trace.csv"));

  const auto stats = nlohmann::json::parse(slurp(dir_ / "rt/runtime.json"));
  ASSERT_EQ(stats["threads"].size(), 1u);
  const auto& cell = stats["threads"][0];
  EXPECT_EQ(cell["name"], "cell");
  EXPECT_NEAR(cell["period_ms"].get<double>(), 28.8 / 29, 1e-6);  // the plant's fine step
  std::vector<std::string> names;
  for (const auto& t : cell["tasks"]) names.push_back(t["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"plant-sense", "vision", "cycle", "feedback", "plant-settle"}));
  // Every release the thread made stepped every task of it; none of them is longer than a period
  // on an idle machine, but a loaded one may overrun: count only what must hold.
  for (const auto& t : cell["tasks"]) EXPECT_EQ(t["cycles"], cell["releases"]) << t["name"];
  EXPECT_GT(cell["releases"].get<int>(), 15000);  // a 17 s cycle at 1 ms
}

TEST_F(RunCli, BadScenariosAreRefusedBeforeRunning) {
  const auto bad =
      run("run " + workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml --set path.robot_speed_mm_s=-1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("path.robot_speed_mm_s"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace workcell::test
