// Random cells drawn within the scenario's documented ranges: each is refused with a reason naming
// a key, or runs and says "ok" only when it met the part within simulation.interception_tolerance_mm
// and followed it within simulation.sync_tolerance_mm without a clipped command.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "test_scenarios.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/sim/simulation.hpp"

using namespace workcell::sim;

namespace {

constexpr int kCells = 60;

// One cell: the thesis's, with the belt, the robot, the part, the plant's errors and the
// controller's choices drawn at random (a Cartesian arm, so that each run is quick).
std::vector<std::string> random_cell(std::mt19937_64& rng) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto pick = [&](std::vector<std::string> words) {
    return words[std::uniform_int_distribution<std::size_t>(0, words.size() - 1)(rng)];
  };
  const double belt = uniform(20, 300);
  return {
      "robot.arm=cartesian-point",
      fmt::format("conveyor.speed_mm_s={}", belt),
      fmt::format("conveyor.regulation_error_pct={}", uniform(0, 1)),
      fmt::format("conveyor.ripple_amplitude_mm_s={}", uniform(0, 0.1) * belt),
      fmt::format("conveyor.seed={}", std::uniform_int_distribution<int>(1, 1000)(rng)),
      fmt::format("belt_encoder.resolution_mm={}", uniform(0.001, 0.5)),
      fmt::format("path.robot_speed_mm_s={}", uniform(50, 600)),
      "path.model=" + pick({"minimum-time", "reduced-torque"}),
      "path.delays=" + pick({"compensated", "compensated", "compensated", "ignored"}),
      fmt::format("workpiece.lateral_mm={}", uniform(-60, 60)),
      fmt::format("workpiece.height_mm={}", uniform(20, 200)),
      fmt::format("workpiece.length_mm={}", uniform(20, 200)),
      fmt::format("motion_controller.preparatory_delay_ms={}", uniform(65, 70)),
      fmt::format("motion_controller.alter_quantum_mm={}", uniform(0.001, 0.05)),
      fmt::format("motion_controller.max_speed_mm_s={}", uniform(300, 1500)),
      fmt::format("supervisor.scheme={}", pick({"1", "2", "3"})),
  };
}

TEST(RandomCells, AreRefusedWithAReasonOrJudgedByTheirTolerances) {
  std::mt19937_64 rng(15);
  std::map<std::string, int> outcomes;
  for (int i = 0; i < kCells; ++i) {
    const auto overrides = random_cell(rng);
    const auto label = fmt::format("cell {}: {}", i, fmt::join(overrides, " "));
    Scenario scenario;
    try {
      scenario = load_scenario(test_support::scenario_path("thesis-cell-100"), overrides);
    } catch (const workcell::config::Error& e) {
      ++outcomes["invalid"];
      ASSERT_FALSE(e.issues().empty()) << label;
      for (const auto& issue : e.issues()) EXPECT_FALSE(issue.key.empty() || issue.message.empty()) << label;
      continue;
    }
    const auto run = simulate(scenario);
    const auto& s = run.summary;
    ++outcomes[s.status];
    if (s.status != "ok") {
      EXPECT_FALSE(s.reason.empty()) << label;
      continue;
    }
    EXPECT_TRUE(s.reason.empty()) << label;
    ASSERT_TRUE(s.interception_miss && s.sync_error) << label;
    EXPECT_LE(*s.interception_miss, scenario.simulation.interception_tolerance) << label;
    EXPECT_LE(s.sync_error->max, scenario.simulation.sync_tolerance) << label;
    EXPECT_EQ(s.clipped_samples, 0) << label;
  }
  std::string counts;
  for (const auto& [status, n] : outcomes) counts += fmt::format(" {} {}", status, n);
  std::cout << "random cells:" << counts << "\n";
  // The draws reach both sides of the judgement, so the checks above were exercised.
  EXPECT_GE(outcomes["ok"], 5) << counts;
  EXPECT_GE(kCells - outcomes["ok"], 5) << counts;
}

}  // namespace
