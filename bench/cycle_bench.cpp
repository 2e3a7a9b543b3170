// Cost of the minimum-time path step (the thesis's T800 needed 1.11 ms for one step of its
// elliptical model) and of simulating one whole operating cycle of the thesis's cell.
#include <benchmark/benchmark.h>

#include <string>

#include "workcell/planning/minimum_time.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"

namespace {

void BM_MinimumTimeInterceptStep(benchmark::State& state) {
  using namespace workcell::planning;
  MinimumTimeModel mt({0.2, {0.0288, 0.0673, 0.0961}});
  PathInput in;
  in.command = workcell::Vec3(0.21, 0.3, -0.1);
  in.part = workcell::Vec3(-0.7, 0.38, -0.25);
  in.belt_speed = 0.1;
  for (auto _ : state) {
    mt.reset();  // stay in the interception phase, the costlier one
    benchmark::DoNotOptimize(mt.step(in));
    in.part.x() += 1e-9;
  }
}
BENCHMARK(BM_MinimumTimeInterceptStep);

// The thesis cell at 100 mm/s, one whole cycle, with each arm of the plant; `realtime_x` is the
// simulated time over the wall time it took.
void BM_SimulateThesisCycle(benchmark::State& state, const char* arm) {
  const auto scenario = workcell::sim::load_scenario(WORKCELL_SOURCE_DIR "/scenarios/thesis-cell-100.toml",
                                                     {std::string("robot.arm=") + arm});
  std::size_t rows = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    const auto run = workcell::sim::simulate(scenario);
    rows = run.trace.rows.size();
    simulated = run.trace.rows.empty() ? 0.0 : run.trace.rows.back().time;
    benchmark::DoNotOptimize(run.summary.status.data());
  }
  state.counters["samples"] = static_cast<double>(rows);
  state.counters["simulated_s"] = simulated;
  state.counters["realtime_x"] =
      benchmark::Counter(simulated * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_SimulateThesisCycle, kinematic, "kinematic")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateThesisCycle, dynamic, "dynamic")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateThesisCycle, cartesian_point, "cartesian-point")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
