#pragma once
// What simulate and run write: trace.csv, summary.json and report.html in the output directory,
// and the line or two they print.
#include <filesystem>
#include <string>

#include "workcell/sim/simulation.hpp"

namespace workcell::cli {

void write_file(const std::filesystem::path& path, const std::string& text);
// Writes the run's files into `dir` (created) and, unless quiet, prints its outcome.
void write_run_outputs(const std::filesystem::path& dir, const sim::RunResult& run, bool quiet);
// The exit status of a run by its summary's status: 0 ok, 3 degraded, 4 failed, 5 refused,
// 6 aborted, 7 timeout, 8 fault (1 and 2 are the CLI's errors and invalid input; docs/formats.md).
int run_exit_status(const sim::Summary& summary);

}  // namespace workcell::cli
