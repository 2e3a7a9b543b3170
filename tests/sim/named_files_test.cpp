// Files named inside a scenario (robot.model, vision.parts_file) are found from the scenario's
// folder, whatever the current directory, and must lie inside the data directory or that folder
// unless workcell --any-path (config::set_any_path) allows otherwise.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "support/paths.hpp"
#include "test_scenarios.hpp"
#include "workcell/config/data_directory.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/sim/scenario.hpp"

using namespace workcell::sim;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), {}};
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A scenario folder in the temporary directory, run from another current directory.
class NamedFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("workcell-named-files-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    cells_ = root_ / "cells";
    fs::create_directories(cells_);
    previous_ = fs::current_path();
    fs::current_path(fs::temp_directory_path());
  }
  void TearDown() override {
    fs::current_path(previous_);
    workcell::config::set_any_path(false);
    fs::remove_all(root_);
  }
  // The thesis cell with `key = "value"` in place of its own line for the key, in cells/cell.toml.
  fs::path scenario_with(const std::string& scenario, const std::string& key, const std::string& value) {
    const auto text =
        std::regex_replace(read(test_support::scenario_path(scenario)), std::regex("\n" + key + " = [^\n]*"),
                           "\n" + key + " = \"" + value + "\"", std::regex_constants::format_first_only);
    const auto file = cells_ / "cell.toml";
    write(file, text);
    return file;
  }
  static int line_of(const fs::path& file, const std::string& needle) {
    const auto text = read(file);
    const auto pos = text.find(needle);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  }
  static std::string error_of(const fs::path& file) {
    try {
      load_scenario(file);
    } catch (const workcell::config::Error& e) {
      return e.what();
    }
    return {};
  }

  fs::path root_, cells_, previous_;
};

const fs::path kSource = workcell::test::source_dir();

TEST_F(NamedFiles, ARobotFileIsFoundFromTheScenariosFolder) {
  auto robot = read(kSource / "robots" / "puma560.toml");
  robot = std::regex_replace(robot, std::regex("name = \"puma560\""), "name = \"my-puma\"");
  write(cells_ / "arms" / "my-puma.toml", robot);
  const auto file = scenario_with("thesis-cell-100", "model", "arms/my-puma.toml");
  const auto s = load_scenario(file);
  ASSERT_TRUE(s.plant.arm.model);
  EXPECT_EQ(s.plant.arm.model->name, "my-puma");
}

TEST_F(NamedFiles, APathOutsideIsRefusedAtItsLineAndKey) {
  const auto file = scenario_with("thesis-cell-100", "model", "../../../../../../etc/passwd");
  const auto e = error_of(file);
  EXPECT_THAT(e, HasSubstr(fmt::format("{}:{}: robot.model: \"../../../../../../etc/passwd\" is /etc/passwd, outside "
                                       "the data directory ",
                                       file.string(), line_of(file, "etc/passwd"))));
  EXPECT_THAT(e, HasSubstr("and " + fs::weakly_canonical(cells_).string() +
                           " (the folder of the file naming it); "
                           "workcell --any-path allows it"));
}

TEST_F(NamedFiles, AnyPathAllowsAFileOutside) {
  write(root_ / "elsewhere" / "arm.toml", read(kSource / "robots" / "puma560.toml"));
  const auto file = scenario_with("thesis-cell-100", "model", "../elsewhere/arm.toml");
  EXPECT_THAT(error_of(file), HasSubstr("robot.model: \"../elsewhere/arm.toml\" is "));
  workcell::config::set_any_path(true);
  EXPECT_EQ(error_of(file), "");
}

TEST_F(NamedFiles, AFileOfTheDataDirectoryIsAllowedByPath) {
  const auto in_data = fs::relative(kSource / "robots" / "puma560.toml", cells_);
  ASSERT_EQ(*in_data.begin(), "..");
  EXPECT_EQ(error_of(scenario_with("thesis-cell-100", "model", in_data.string())), "");
}

TEST_F(NamedFiles, ThePartsLibraryIsFoundFromTheScenariosFolder) {
  write(cells_ / "parts.toml", read(kSource / "data" / "parts.toml"));
  const auto text = std::regex_replace(read(test_support::scenario_path("thesis-cell-camera")),
                                       std::regex("\n\\[vision\\]\n"), "\n[vision]\nparts_file = \"parts.toml\"\n");
  write(cells_ / "camera.toml", text);
  EXPECT_EQ(error_of(cells_ / "camera.toml"), "");
  fs::remove(cells_ / "parts.toml");
  EXPECT_THAT(error_of(cells_ / "camera.toml"), HasSubstr((cells_ / "parts.toml").string()));
}

}  // namespace
