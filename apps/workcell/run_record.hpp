#pragma once
// Provenance of a run: run.json in every output directory a command writes, and the default output
// directory of a run with --set overrides (docs/cli.md#runjson).
#include <filesystem>
#include <string>
#include <vector>

#include "exit_status.hpp"

namespace workcell::cli {

// Called by main before parsing: the command line, the working directory and the start time.
void record_invocation(int argc, const char* const* argv);

struct RunRecord {
  std::filesystem::path scenario;      // the scenario or cell file read; empty when none (experiment)
  std::vector<std::string> overrides;  // --set KEY=VALUE, in the order given
  // The other files it read: sim::Scenario::inputs, design::Cell::inputs, experiment::Experiment::inputs.
  std::vector<std::filesystem::path> inputs;
};

// run.json: program version and commit, command line, working directory, the scenario's path and
// SHA-256, the same of every other file read, the overrides as key/value, start time (UTC) and the exit status.
std::string run_json(const RunRecord& record, ExitStatus status);

// The output directory when --out is not given: the scenario's `directory`, or with overrides,
// "DIRECTORY+HASH", HASH the first 8 hex digits of the SHA-256 of the overrides in effect (the last
// of each key), sorted by key, one "KEY=VALUE\n" each; an override of output.directory is taken as
// given.
std::filesystem::path default_output_directory(const std::filesystem::path& directory,
                                               const std::vector<std::string>& overrides);

}  // namespace workcell::cli
