// workcell: simulator, controller and design tool for a vision-guided conveyor-tracking robot cell.
#include <fmt/core.h>

#include <exception>
#include <string>

#include "commands.hpp"
#include "workcell/config/data_directory.hpp"
#include "workcell/config/reader.hpp"

int main(int argc, char** argv) {
  CLI::App app{"workcell: simulate, control and design a vision-guided robot cell that tracks a conveyor"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "workcell " WORKCELL_VERSION);
  // Runs while parsing, before the sub-command's own callback loads any robot or part.
  const auto use_data_dir = [](const std::string& dir) { workcell::config::set_data_directory_option(dir); };
  app.add_option_function<std::string>("--data-dir", use_data_dir,
                                       "Folder with robots/ and data/ (default: $WORKCELL_DATA_DIR, then "
                                       "../share/workcell beside the binary)")
      ->type_name("DIR");
  const auto use_any_path = [](std::int64_t) { workcell::config::set_any_path(true); };
  app.add_flag_function("--any-path", use_any_path,
                        "Let files named inside scenarios and cells (robot.model, vision.parts_file) lie outside the "
                        "data directory and the naming file's folder");
  workcell::cli::register_simulate_command(app);
  workcell::cli::register_robot_command(app);
  workcell::cli::register_vision_command(app);
  workcell::cli::register_design_command(app);
  workcell::cli::register_tune_command(app);
  workcell::cli::register_experiment_command(app);
  workcell::cli::register_run_command(app);
  workcell::cli::register_cell_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const workcell::config::Error& e) {
    // Bad input: every problem with file, line and key, and nothing was run.
    fmt::print(stderr, "error: invalid input\n{}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
