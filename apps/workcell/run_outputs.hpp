#pragma once
// What simulate and run write: trace.csv, summary.json, report.html and run.json in the output
// directory, and the line or two they print.
#include <filesystem>
#include <functional>
#include <string>

#include "run_record.hpp"
#include "workcell/sim/simulation.hpp"

namespace workcell::cli {

void write_file(const std::filesystem::path& path, const std::string& text);
// Checks, before a run, that `dir` can take its files: a directory of its own that is new, empty or
// holds only a previous run's files, whose parent can be made and written. Throws
// std::runtime_error naming the directory.
void check_output_directory(const std::filesystem::path& dir);
// Writes the run's files into a directory beside `dir` and renames it into place, so that `dir`
// holds one run's complete files or the previous run's untouched; unless quiet, prints its
// outcome. Checks `dir` first as check_output_directory does. run.json records `record` with the
// run's exit status; `runtime_json`, when not empty, goes in with them as runtime.json (workcell run).
// Lets `write` fill a fresh directory beside `dir` and renames it into place, so that `dir` holds
// one run's complete files or the previous run's untouched. Checks `dir` first as
// check_output_directory does; throws std::runtime_error naming it.
void write_output_directory(const std::filesystem::path& dir,
                            const std::function<void(const std::filesystem::path& fresh)>& write);
void write_run_outputs(const std::filesystem::path& dir, const sim::RunResult& run, const RunRecord& record, bool quiet,
                       const std::string& runtime_json = {});

}  // namespace workcell::cli
