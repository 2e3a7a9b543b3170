#pragma once
// Each sub-command of the workcell CLI registers itself on the application here.
#include <CLI/CLI.hpp>

namespace workcell::cli {

void register_simulate_command(CLI::App& app);
void register_robot_command(CLI::App& app);
void register_vision_command(CLI::App& app);
void register_design_command(CLI::App& app);
void register_tune_command(CLI::App& app);
void register_experiment_command(CLI::App& app);
void register_run_command(CLI::App& app);
void register_cell_command(CLI::App& app);

}  // namespace workcell::cli
