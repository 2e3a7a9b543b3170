#pragma once
// What simulate and run write: trace.csv, summary.json and report.html in the output directory,
// and the line or two they print.
#include <filesystem>
#include <string>

#include "workcell/sim/simulation.hpp"

namespace workcell::cli {

void write_file(const std::filesystem::path& path, const std::string& text);
// Checks, before a run, that `dir` can take its files: a directory of its own that is new, empty or
// holds only a previous run's files, whose parent can be made and written. Throws
// std::runtime_error naming the directory.
void check_output_directory(const std::filesystem::path& dir);
// Writes the run's files into a directory beside `dir` and renames it into place, so that `dir`
// holds one run's complete files or the previous run's untouched; unless quiet, prints its
// outcome. Checks `dir` first as check_output_directory does. `runtime_json`, when not empty, goes
// in with them as runtime.json (workcell run).
void write_run_outputs(const std::filesystem::path& dir, const sim::RunResult& run, bool quiet,
                       const std::string& runtime_json = {});
// The exit status of a run by its summary's status: 0 ok, 3 degraded, 4 failed, 5 refused,
// 6 aborted, 7 timeout, 8 fault (1 and 2 are the CLI's errors and invalid input; docs/formats.md).
int run_exit_status(const sim::Summary& summary);

}  // namespace workcell::cli
