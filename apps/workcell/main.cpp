// workcell: simulator, controller and design tool for a vision-guided conveyor-tracking robot cell.
#include <fmt/core.h>

#include <exception>
#include <stdexcept>
#include <string>

#include "build_info.hpp"
#include "commands.hpp"
#include "exit_status.hpp"
#include "run_record.hpp"
#include "workcell/config/data_directory.hpp"
#include "workcell/config/reader.hpp"

int main(int argc, char** argv) {
  using workcell::cli::code;
  using workcell::cli::ExitStatus;
  workcell::cli::record_invocation(argc, argv);
  CLI::App app{"workcell: simulate, control and design a vision-guided robot cell that tracks a conveyor"};
  // At most one here, and none checked after parsing: so that a mistyped command is named as not
  // expected rather than met with "a subcommand is required".
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", fmt::format("workcell {} (commit {})", workcell::cli::program_version(),
                                                workcell::cli::program_commit()));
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
  app.footer("Exit status: 0 ok, 1 error, 2 bad input or usage, 3 degraded, 4 failed, 5 refused or no solution, "
             "6 aborted, 7 timeout, 8 fault (docs/cli.md)");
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
    if (app.get_subcommands().empty()) throw CLI::RequiredError("A subcommand");
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a sub-command's own status (exit_with), already reported
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message; --help and --version exit 0, every other parse error is bad usage.
    return app.exit(e) == 0 ? 0 : code(ExitStatus::bad_input);
  } catch (const workcell::config::Error& e) {
    // Bad input: every problem with file, line and key, and nothing was run.
    fmt::print(stderr, "error: invalid input\n{}\n", e.what());
    return code(ExitStatus::bad_input);
  } catch (const std::invalid_argument& e) {
    // A value the commands check themselves (an option's numbers, a part's name, an image), named.
    fmt::print(stderr, "error: {}\n", e.what());
    return code(ExitStatus::bad_input);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return code(ExitStatus::error);
  }
  return 0;
}
