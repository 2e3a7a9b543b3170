// A long production line (docs/line.md): scenarios/line-one-robot.toml, one PUMA kinematic arm of
// the thesis cell, parts every 1600 mm. `realtime_x` is the line's simulated time over the wall
// time; `rss_mb_at_1000` and `rss_mb_at_end` the resident size when the 1,000th and the last part's
// record came out of the run, and `peak_rss_mb_*` the largest until then, so that a flat memory
// shows as equal figures.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "workcell/line/line_scenario.hpp"
#include "workcell/line/line_simulation.hpp"

namespace {

// The resident size now, MB (/proc/self/statm's second field is in pages).
double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

// The largest resident size so far, MB (/proc/self/status, VmHWM in kB): what `time -v` reports.
double peak_resident_mb() {
  std::ifstream status("/proc/self/status");
  for (std::string key; status >> key;) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb * 1024 / 1e6;
    }
  }
  return 0.0;
}

void BM_LineOneRobot(benchmark::State& state) {
  const auto parts = state.range(0);
  const auto line = workcell::line::load_line_scenario(WORKCELL_SOURCE_DIR "/scenarios/line-one-robot.toml",
                                                       {"line.stream.parts=" + std::to_string(parts)});
  double simulated = 0.0, rss_at_1000 = 0.0, rss_at_end = 0.0, peak_at_1000 = 0.0, peak_at_end = 0.0;
  int served = 0;
  for (auto _ : state) {
    std::int64_t handed = 0;
    const auto result = workcell::line::simulate_line(line, [&](const workcell::line::PartRecord&) {
      if (++handed == 1000) rss_at_1000 = resident_mb(), peak_at_1000 = peak_resident_mb();
      if (handed == parts) rss_at_end = resident_mb(), peak_at_end = peak_resident_mb();
    });
    simulated += result.duration;
    served = result.outcomes[static_cast<std::size_t>(workcell::line::Outcome::served)];
  }
  state.counters["parts_served"] = served;
  state.counters["rss_mb_at_1000"] = rss_at_1000;
  state.counters["rss_mb_at_end"] = rss_at_end;
  state.counters["peak_rss_mb_at_1000"] = peak_at_1000;
  state.counters["peak_rss_mb_at_end"] = peak_at_end;
  // Over the wall time (UseRealTime): the CPU time is the Time column's neighbour.
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LineOneRobot)->Arg(10'000)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
