// Issue 16, runs that can be traced: run.json in every output directory a command writes, and a
// default output directory of its own for a run with --set overrides (docs/cli.md#runjson).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/paths.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using workcell::test::slurp;

namespace {

class RunRecord : public workcell::test::CliTest {
 protected:
  static nlohmann::json record(const fs::path& dir) { return nlohmann::json::parse(slurp(dir / "run.json")); }
  // The shipped scenario with its output directory inside this test's folder.
  fs::path scenario_writing_to(const std::string& directory) const {
    std::string text = slurp(workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml");
    const std::string shipped = "directory = \"out/thesis-cell-100\"";
    text.replace(text.find(shipped), shipped.size(), "directory = \"" + (dir_ / directory).string() + "\"");
    const auto file = dir_ / "cell.toml";
    std::ofstream(file) << text;
    return file;
  }
  // The file's SHA-256 as sha256sum computes it.
  std::string sha256sum(const fs::path& f) const {
    EXPECT_EQ(std::system(("sha256sum " + f.string() + " > " + (dir_ / "sum").string()).c_str()), 0);
    return slurp(dir_ / "sum").substr(0, 64);
  }
};

const std::string kScenario = workcell::test::source_dir() + "/scenarios/thesis-cell-100.toml";

TEST_F(RunRecord, SimulateRecordsProgramCommandLineScenarioAndOverrides) {
  const auto out = dir_ / "out";
  // In a time zone far from UTC, so that a local time would show.
  const auto r = run("simulate --quiet --set conveyor.speed_mm_s=150 " + kScenario +
                         " --set path.delays=ignored --set conveyor.speed_mm_s=120 --out " + out.string(),
                     {"TZ=Asia/Tokyo"});
  ASSERT_EQ(r.status, 3) << r.err;  // degraded: the delays ignored
  const auto j = record(out);
  EXPECT_EQ(j["format"], "workcell-run-1");
  const auto version = run("--version").out;
  EXPECT_EQ(version, "workcell " + j["program"]["version"].get<std::string>() + " (commit " +
                         j["program"]["commit"].get<std::string>() + ")\n");
  const std::vector<std::string> args = j["command_line"];
  ASSERT_EQ(args.size(), 12u);
  EXPECT_EQ(args[0], workcell::test::workcell_cli());
  EXPECT_EQ(args[5], kScenario);
  EXPECT_EQ(j["working_directory"], fs::current_path().string());
  EXPECT_EQ(j["scenario"]["path"], kScenario);
  EXPECT_EQ(j["scenario"]["sha256"], sha256sum(kScenario));
  // Each key once, with the value in effect, in the order first given.
  EXPECT_EQ(j["overrides"].dump(), R"({"conveyor.speed_mm_s":"120","path.delays":"ignored"})");
  const auto start = j["start_time_utc"].get<std::string>();
  EXPECT_TRUE(std::regex_match(start, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << start;
  std::tm utc{};
  std::istringstream(start) >> std::get_time(&utc, "%Y-%m-%dT%H:%M:%SZ");
  EXPECT_LT(std::abs(std::difftime(std::time(nullptr), timegm(&utc))), 600) << start;
  EXPECT_EQ(j["exit_status"], 3);
  // Provenance stays out of the summary, so that the golden results do not change.
  EXPECT_THAT(slurp(out / "summary.json"), Not(HasSubstr("command_line")));
}

TEST_F(RunRecord, HashesEveryFileTheRunRead) {
  // The scenario's arm from a robot file beside it; the controller's model from the data directory.
  const auto file = scenario_writing_to("plain");
  std::string text = slurp(file);
  const std::string shipped = "model = \"puma560\"";
  text.replace(text.find(shipped), shipped.size(), "model = \"arm.toml\"");
  std::ofstream(file) << text;
  const auto arm = dir_ / "arm.toml";
  fs::copy_file(workcell::test::source_dir() + "/robots/puma560.toml", arm);
  const auto inputs = [&] {
    const auto r = run("simulate --quiet " + file.string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 0) << r.err;
    std::map<std::string, std::string> by_name;
    const auto j = record(dir_ / "out");
    for (const auto& input : j["inputs"])
      by_name[fs::path(input["path"].get<std::string>()).filename().string()] = input["sha256"];
    return by_name;
  };
  const auto before = inputs();
  EXPECT_EQ(before.size(), 2u);
  EXPECT_EQ(before.at("arm.toml"), sha256sum(arm));
  EXPECT_EQ(before.at("puma560-thesis.toml"), sha256sum(workcell::test::source_dir() + "/robots/puma560-thesis.toml"));
  // A changed robot file is a changed hash, and nothing else changes.
  std::ofstream(arm, std::ios::app) << "# edited\n";
  const auto after = inputs();
  EXPECT_NE(after.at("arm.toml"), before.at("arm.toml"));
  EXPECT_EQ(after.at("arm.toml"), sha256sum(arm));
  EXPECT_EQ(after.at("puma560-thesis.toml"), before.at("puma560-thesis.toml"));
}

TEST_F(RunRecord, HashesThePartsLibraryOfACameraRun) {
  const auto scenario = workcell::test::source_dir() + "/scenarios/thesis-cell-camera.toml";
  ASSERT_EQ(run("simulate --quiet " + scenario + " --out " + (dir_ / "out").string()).status, 0);
  std::vector<std::string> names;
  const auto j = record(dir_ / "out");
  for (const auto& input : j["inputs"]) names.push_back(fs::path(input["path"].get<std::string>()).filename().string());
  EXPECT_THAT(names, ::testing::Contains("parts.toml"));
  EXPECT_THAT(names, ::testing::Contains("puma560.toml"));
  // design reads the library of a camera cell too (a scenario is a cell file).
  const auto r = run("design " + scenario + " --sweep --out " + (dir_ / "design").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto design = record(dir_ / "design")["inputs"];
  ASSERT_EQ(design.size(), 1u);
  EXPECT_EQ(fs::path(design[0]["path"].get<std::string>()).filename(), "parts.toml");
}

TEST_F(RunRecord, OverridesGetTheirOwnDefaultDirectory) {
  const auto file = scenario_writing_to("plain").string();
  ASSERT_EQ(run("simulate --quiet " + file).status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "plain" / "run.json"));
  const auto a = run("simulate " + file + " --set conveyor.speed_mm_s=150 --set path.robot_speed_mm_s=250");
  ASSERT_EQ(a.status, 0) << a.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(a.out, m, std::regex("wrote (.*/plain\\+[0-9a-f]{8})\n"))) << a.out;
  const fs::path overridden = m[1].str();
  EXPECT_EQ(record(overridden)["overrides"]["conveyor.speed_mm_s"], "150");
  // The plain run's results are untouched; the same overrides in another order find the same directory.
  EXPECT_EQ(record(dir_ / "plain")["overrides"].dump(), "{}");
  const auto b = run("simulate --set path.robot_speed_mm_s=250 --set conveyor.speed_mm_s=150 " + file);
  EXPECT_THAT(b.out, HasSubstr("wrote " + overridden.string() + "\n"));
  // An output directory given by --set is the user's: taken as given.
  ASSERT_EQ(run("simulate --quiet " + file + " --set output.directory=" + (dir_ / "mine").string()).status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "mine" / "run.json"));
}

TEST_F(RunRecord, DesignAndExperimentRecordTheirRunsToo) {
  const auto cell = workcell::test::source_dir() + "/cells/thesis-cell.toml";
  ASSERT_EQ(run("design " + cell + " --sweep --out " + (dir_ / "design").string()).status, 0);
  const auto design = record(dir_ / "design");
  EXPECT_EQ(design["scenario"]["path"], cell);
  EXPECT_EQ(design["scenario"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(design["exit_status"], 0);
  ASSERT_EQ(run("design " + workcell::test::source_dir() + "/cells/slow-robot.toml --sweep --out " +
                (dir_ / "infeasible").string())
                .status,
            5);
  EXPECT_EQ(record(dir_ / "infeasible")["exit_status"], 5);
  ASSERT_EQ(run("experiment thesis-I --out " + (dir_ / "thesis-I").string()).status, 0);
  const auto experiment = record(dir_ / "thesis-I");
  EXPECT_TRUE(experiment["scenario"].is_null());
  EXPECT_EQ(experiment["command_line"][1], "experiment");
  // thesis-I reads one file, the parts library, and hashes it.
  const auto parts = workcell::test::source_dir() + "/data/parts.toml";
  ASSERT_EQ(experiment["inputs"].size(), 1u);
  EXPECT_EQ(fs::path(experiment["inputs"][0]["path"].get<std::string>()).filename(), "parts.toml");
  EXPECT_EQ(experiment["inputs"][0]["sha256"], sha256sum(parts));
}

}  // namespace
