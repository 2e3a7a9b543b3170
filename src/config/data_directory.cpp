#include "workcell/config/data_directory.hpp"

#include <fmt/core.h>

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

namespace workcell::config {

namespace fs = std::filesystem;

namespace {

bool is_existing_directory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// The folder named on the marker's first line; nothing when there is no marker.
std::optional<fs::path> read_marker(const fs::path& marker) {
  std::ifstream in(marker);
  std::string line;
  if (!std::getline(in, line) || line.empty()) return std::nullopt;
  return fs::path(line);
}

// An option or variable the user set: used as given, or an error naming it.
DataDirectory given(const fs::path& dir, std::string origin) {
  if (!is_existing_directory(dir))
    throw std::runtime_error(fmt::format("data directory {} (from {}): no such directory", dir.string(), origin));
  return {dir, std::move(origin)};
}

struct ProcessDataDirectory {
  std::mutex mutex;
  std::optional<fs::path> option;
  std::optional<DataDirectory> found;
  bool any_path = false;
};

ProcessDataDirectory& process_data_directory() {
  static ProcessDataDirectory state;
  return state;
}

// `path` is `folder` or lies below it; both already resolved.
bool lies_in(const fs::path& path, const fs::path& folder) {
  const auto relative = path.lexically_relative(folder);
  return !relative.empty() && *relative.begin() != "..";
}

fs::path resolved(const fs::path& p) {
  std::error_code ec;
  auto r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

}  // namespace

DataDirectory find_data_directory(const DataDirectorySources& sources) {
  if (sources.option) return given(*sources.option, "--data-dir");
  if (sources.environment) return given(*sources.environment, kDataDirectoryVariable);

  std::vector<std::string> looked{"--data-dir: not given", fmt::format("{}: not set", kDataDirectoryVariable)};
  if (sources.executable.empty()) {
    looked.emplace_back("the executable's folder: unknown");
  } else {
    const fs::path bin = sources.executable.parent_path();
    const fs::path installed = (bin / ".." / "share" / "workcell").lexically_normal();
    if (is_existing_directory(installed)) return {installed, "install layout"};
    looked.push_back(fmt::format("{} (install layout): no such directory", installed.string()));

    const fs::path marker = bin / kBuildTreeMarker;
    const auto source_tree = read_marker(marker);
    if (source_tree && is_existing_directory(*source_tree)) return {*source_tree, "build tree, " + marker.string()};
    looked.push_back(source_tree ? fmt::format("{} (build tree, named in {}): no such directory", source_tree->string(),
                                               marker.string())
                                 : fmt::format("{} (build tree): no such file", marker.string()));
  }
  std::string message = "no data directory (robots/ and data/) found; looked at, in order:";
  for (const auto& place : looked) message += "\n  " + place;
  message += fmt::format("\nname one with --data-dir DIR or {}", kDataDirectoryVariable);
  throw std::runtime_error(message);
}

DataDirectorySources process_data_sources(std::optional<fs::path> option) {
  DataDirectorySources sources{std::move(option), std::nullopt, {}};
  if (const char* value = std::getenv(kDataDirectoryVariable); value != nullptr && *value != '\0')
    sources.environment = value;
  std::error_code ec;
  sources.executable = fs::read_symlink("/proc/self/exe", ec);  // Linux; stays empty where there is none
  return sources;
}

void set_data_directory_option(fs::path dir) {
  auto& state = process_data_directory();
  const std::lock_guard lock(state.mutex);
  state.option = std::move(dir);
  state.found.reset();
}

DataDirectory data_directory() {
  auto& state = process_data_directory();
  const std::lock_guard lock(state.mutex);
  if (!state.found) state.found = find_data_directory(process_data_sources(state.option));
  return *state.found;
}

void set_any_path(bool allowed) {
  auto& state = process_data_directory();
  const std::lock_guard lock(state.mutex);
  state.any_path = allowed;
}

fs::path resolve_named_file(const fs::path& naming_file, std::string_view value) {
  if (value.empty()) throw std::invalid_argument("an empty path names no file");
  const fs::path folder = naming_file.parent_path();
  const fs::path file = fs::path(value).is_absolute() ? fs::path(value) : folder / value;
  {
    auto& state = process_data_directory();
    const std::lock_guard lock(state.mutex);
    if (state.any_path) return file;
  }
  const auto where = resolved(file), own = resolved(folder.empty() ? fs::path(".") : folder);
  if (lies_in(where, own)) return file;
  std::string data = "no data directory";
  try {
    const auto dir = resolved(data_directory().path);
    if (lies_in(where, dir)) return file;
    data = "the data directory " + dir.string();
  } catch (const std::runtime_error&) {
  }
  throw std::invalid_argument(fmt::format("\"{}\" is {}, outside {} and {} (the folder of the file naming it); "
                                          "workcell --any-path allows it",
                                          value, where.string(), data, own.string()));
}

}  // namespace workcell::config
