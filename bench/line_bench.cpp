// A long production line (docs/line.md): scenarios/line-one-robot.toml, one PUMA kinematic arm of
// the thesis cell, parts every 1600 mm. `realtime_x` is the line's simulated time over the wall
// time; `rss_mb_at_1000` and `rss_mb_at_end` the resident size when the 1,000th and the last part's
// record came out of the first run, and `peak_rss_mb_*` the largest until then, so that a flat memory
// shows as equal figures. It runs twice: `parts_*` count the outcomes of the records handed on
// (every part accounted for when they add up to the arrivals), and `same_records` is 1 when both
// runs wrote byte-identical parts.csv rows (FNV-1a of every row).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "workcell/line/line_scenario.hpp"
#include "workcell/line/line_simulation.hpp"
#include "workcell/line/output.hpp"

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

// FNV-1a, 64 bits, folded over the bytes given.
std::uint64_t fnv1a(std::uint64_t hash, const std::string& bytes) {
  for (const unsigned char c : bytes) hash = (hash ^ c) * 0x100000001b3ULL;
  return hash;
}

void BM_LineOneRobot(benchmark::State& state) {
  const auto parts = state.range(0);
  const auto line = workcell::line::load_line_scenario(WORKCELL_SOURCE_DIR "/scenarios/line-one-robot.toml",
                                                       {"line.stream.parts=" + std::to_string(parts)});
  double simulated = 0.0, rss_at_1000 = 0.0, rss_at_end = 0.0, peak_at_1000 = 0.0, peak_at_end = 0.0;
  std::array<std::int64_t, 3> outcomes{};  // of the last run's records, by Outcome
  std::vector<std::uint64_t> digests;
  for (auto _ : state) {
    std::int64_t handed = 0;
    std::uint64_t digest = 0xcbf29ce484222325ULL;
    std::ostringstream row;
    outcomes = {};
    const auto result = workcell::line::simulate_line(line, [&](const workcell::line::PartRecord& record) {
      // The memory of the first run: the second starts where the first's allocations left off.
      const bool first_run = digests.empty();
      if (++handed == 1000 && first_run) rss_at_1000 = resident_mb(), peak_at_1000 = peak_resident_mb();
      if (handed == parts && first_run) rss_at_end = resident_mb(), peak_at_end = peak_resident_mb();
      ++outcomes[static_cast<std::size_t>(record.outcome)];
      row.str("");
      workcell::line::write_parts_csv_row(record, line, row);
      digest = fnv1a(digest, row.str());
    });
    simulated += result.duration;
    digests.push_back(digest);
  }
  using workcell::line::Outcome;
  state.counters["parts_arrived"] = static_cast<double>(parts);
  state.counters["parts_served"] = static_cast<double>(outcomes[static_cast<std::size_t>(Outcome::served)]);
  state.counters["parts_missed"] = static_cast<double>(outcomes[static_cast<std::size_t>(Outcome::missed)]);
  state.counters["parts_rejected"] = static_cast<double>(outcomes[static_cast<std::size_t>(Outcome::rejected)]);
  state.counters["same_records"] = digests.size() == 2 && digests[0] == digests[1] ? 1 : 0;
  state.counters["rss_mb_at_1000"] = rss_at_1000;
  state.counters["rss_mb_at_end"] = rss_at_end;
  state.counters["peak_rss_mb_at_1000"] = peak_at_1000;
  state.counters["peak_rss_mb_at_end"] = peak_at_end;
  // Over the wall time (UseRealTime): the CPU time is the Time column's neighbour.
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LineOneRobot)->Arg(10'000)->Iterations(2)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
