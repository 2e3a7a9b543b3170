#pragma once
// The data directory: the robot files (robots/*.toml) and the parts library (data/parts.toml) that
// ship with workcell. It is found at run time, not compiled in, so that an installed or moved binary
// finds its own data.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace workcell::config {

// What the search reads, passed in so that it can be tested apart from this process.
struct DataDirectorySources {
  std::optional<std::filesystem::path> option;       // workcell --data-dir DIR
  std::optional<std::filesystem::path> environment;  // $WORKCELL_DATA_DIR
  std::filesystem::path executable;                  // the running program; empty when unknown
};

// The directory found, and which of the sources named it (for messages).
struct DataDirectory {
  std::filesystem::path path;
  std::string origin;
};

// The environment variable read by process_data_sources().
inline constexpr char kDataDirectoryVariable[] = "WORKCELL_DATA_DIR";
// A one-line file beside a build-tree executable naming the source tree; CMake writes it and does
// not install it.
inline constexpr std::string_view kBuildTreeMarker = "workcell-data-dir.txt";

// In order of precedence: the option, the environment variable, <executable's folder>/../share/workcell
// (the install layout), then the folder named in the build-tree marker beside the executable.
// The first two are taken whenever given, so that a mistyped one is an error rather than a silent
// fall-back; the last two only when they are directories. Throws std::runtime_error naming every
// place looked when no directory is found.
DataDirectory find_data_directory(const DataDirectorySources& sources);

// This process's sources: OPTION, $WORKCELL_DATA_DIR (unless empty) and /proc/self/exe.
DataDirectorySources process_data_sources(std::optional<std::filesystem::path> option);

// The --data-dir of this process; the next data_directory() searches again with it.
void set_data_directory_option(std::filesystem::path dir);

// This process's data directory, found on first use and kept.
DataDirectory data_directory();

// Whether a file named inside another (a scenario's robot.model, vision.parts_file) may lie anywhere:
// workcell --any-path. By default it must lie inside the data directory or the naming file's folder.
void set_any_path(bool allowed);

// The file `value` names inside `naming_file`: a relative path is taken from the naming file's
// folder, not the current directory. Unless set_any_path(true), it must lie (symbolic links and ..
// resolved) inside the data directory or the naming file's folder. Throws std::invalid_argument
// saying where it points and where it may; whether it exists is the reader's to say.
std::filesystem::path resolve_named_file(const std::filesystem::path& naming_file, std::string_view value);

}  // namespace workcell::config
