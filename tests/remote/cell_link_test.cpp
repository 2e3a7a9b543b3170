// The controller and the cell emulator in two processes on loopback, as a user runs them: the same
// synchronisation as simulate, and the faults — either side killed, a burst of bad packets.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/cli.hpp"
#include "support/paths.hpp"

extern char** environ;

namespace workcell::test {
namespace {

using namespace std::chrono_literals;

// `workcell ARGS...` started in the background, its stdout in a file.
class Background {
 public:
  Background(std::vector<std::string> args, std::filesystem::path out) : out_(std::move(out)) {
    args.insert(args.begin(), workcell::test::workcell_cli());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, argv.front(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Background() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      wait();
    }
  }
  void kill_now() { kill(pid_, SIGKILL); }
  // The exit status; -1 when killed by a signal.
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    done_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string output() const { return slurp(out_); }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  std::filesystem::path out_;
};

class CellLink : public CliTest {
 protected:
  // Starts the emulator on a free port; returns "127.0.0.1:PORT" once it listens.
  std::string serve(const std::string& scenario, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"cell", "serve", scenario, "--listen", "127.0.0.1:0"};
    args.insert(args.end(), extra.begin(), extra.end());
    emulator_ = std::make_unique<Background>(args, dir_ / "cell.log");
    EXPECT_TRUE(emulator_->started());
    const std::regex listening("listening on (127\\.0\\.0\\.1:[0-9]+)");
    for (int i = 0; i < 500; ++i) {  // 10 s at most for it to start
      std::smatch m;
      const auto text = emulator_->output();
      if (std::regex_search(text, m, listening)) return m[1];
      std::this_thread::sleep_for(20ms);
    }
    ADD_FAILURE() << "the emulator did not listen: " << emulator_->output();
    return "";
  }
  std::unique_ptr<Background> controller(const std::string& scenario, const std::string& cell,
                                         std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"run", scenario, "--cell", cell, "--quiet", "--out", (dir_ / "run").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Background>(args, dir_ / "run.log");
  }
  nlohmann::json json(const std::filesystem::path& file) { return nlohmann::json::parse(slurp(file)); }

  std::unique_ptr<Background> emulator_;
};

const std::string kFeedback = workcell::test::source_dir() + "/scenarios/thesis-cell-feedback.toml";

TEST_F(CellLink, TwoProcessesSynchroniseAsTheSimulatorDoes) {
  const auto sim = run("simulate " + kFeedback + " --quiet --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto cell = serve(kFeedback);
  auto ctl = controller(kFeedback, cell);
  ASSERT_EQ(ctl->wait(), 0) << ctl->output() << slurp(dir_ / "run/summary.json");
  EXPECT_EQ(emulator_->wait(), 0) << emulator_->output();

  const auto a = json(dir_ / "sim/summary.json")["sync_error_mm"];
  const auto b = json(dir_ / "run/summary.json")["sync_error_mm"];
  ASSERT_TRUE(b.is_object()) << slurp(dir_ / "run/summary.json");
  for (const char* k : {"max", "rms", "mean", "peak_to_peak"})
    EXPECT_NEAR(b[k].get<double>(), a[k].get<double>(), 0.1) << k;
  const auto rt = json(dir_ / "run/runtime.json");
  EXPECT_EQ(rt["mode"], "cell link");
  EXPECT_EQ(rt["robot_states"], rt["commands"]);
  EXPECT_GT(rt["state_to_command"]["count"].get<int>(), 500);
  EXPECT_EQ(rt["link"]["accepted"], rt["link"]["received"]);  // nothing the cell sent was dropped
}

const std::string kFeedbackProcess = workcell::test::source_dir() + "/placement/feedback-process.toml";

// The synchronisation error of two runs' summaries, within 0.1 mm.
void expect_same_synchronisation(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_TRUE(b.is_object()) << b.dump();
  for (const char* k : {"max", "rms", "mean", "peak_to_peak"})
    EXPECT_NEAR(b[k].get<double>(), a[k].get<double>(), 0.1) << k;
}

// The effector's true rotation at the last synchronisation row of a run's trace.csv, deg.
double final_effector_rotation_deg(const std::filesystem::path& trace) {
  std::istringstream lines(slurp(trace));
  std::string line;
  const auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::istringstream in(text);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    return cells;
  };
  std::getline(lines, line);
  const auto header = split(line);
  const auto column =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), "effector_rotation_deg") - header.begin());
  double last = NAN;
  while (std::getline(lines, line)) {
    const auto cells = split(line);
    if (column < cells.size() && cells[1] == "synchronise") last = std::stod(cells[column]);
  }
  return last;
}

TEST_F(CellLink, AnEffectorTurnedToThePartTurnsOverTheLinkAsInTheSimulator) {
  const auto k100 = source_dir() + "/scenarios/thesis-cell-100.toml";
  const std::vector<std::string> turned{"--set", "path.orient_effector=true", "--set", "workpiece.theta_deg=30"};
  const auto sim =
      run(std::string("simulate ") + k100 + " --set path.orient_effector=true --set workpiece.theta_deg=30" +
          " --quiet --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto cell = serve(k100, turned);
  auto ctl = controller(k100, cell, turned);
  ASSERT_EQ(ctl->wait(), 0) << ctl->output() << slurp(dir_ / "run/summary.json");
  EXPECT_EQ(emulator_->wait(), 0) << emulator_->output();
  expect_same_synchronisation(json(dir_ / "sim/summary.json")["sync_error_mm"],
                              json(dir_ / "run/summary.json")["sync_error_mm"]);
  // The PUMA's tool turned to the part over the link, as in the simulator.
  EXPECT_NEAR(final_effector_rotation_deg(dir_ / "sim/trace.csv"), 30.0, 0.01);
  EXPECT_NEAR(final_effector_rotation_deg(dir_ / "run/trace.csv"), 30.0, 0.01);
}

TEST_F(CellLink, TheFeedbackTaskInAThirdProcessOverDdsSynchronisesAsTheSimulatorDoes) {
  const auto sim = run("simulate " + kFeedback + " --quiet --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto cell = serve(kFeedback);
  // The only change from the two-process test: the placement file (the run starts the feedback
  // process itself).
  auto ctl = controller(kFeedback, cell, {"--placement", kFeedbackProcess});
  ASSERT_EQ(ctl->wait(), 0) << ctl->output() << slurp(dir_ / "run/summary.json");
  EXPECT_EQ(emulator_->wait(), 0) << emulator_->output();
  expect_same_synchronisation(json(dir_ / "sim/summary.json")["sync_error_mm"],
                              json(dir_ / "run/summary.json")["sync_error_mm"]);
  EXPECT_EQ(json(dir_ / "run/summary.json")["status"], "ok") << slurp(dir_ / "run/summary.json");
  const auto rt = json(dir_ / "run/runtime.json");
  const auto& f = rt["feedback_elsewhere"];
  ASSERT_TRUE(f.is_object()) << rt.dump();
  // One counters sample per feedback release (here every robot period), each answered.
  EXPECT_EQ(f["counters_sent"], rt["robot_states"]);
  EXPECT_GE(f["results"].get<int>(), f["counters_sent"].get<int>() - 1 - f["late_results"].get<int>());
}

TEST_F(CellLink, WithoutACellTheRunStartsTheEmulatorAndRunsTheFeedbackOnAThreadOfItsOwn) {
  const auto sim = run("simulate " + kFeedback + " --quiet --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto r = run("run " + kFeedback + " --quiet --placement " + workcell::test::source_dir() +
                     "/placement/feedback-thread.toml --out " + (dir_ / "run").string());
  ASSERT_EQ(r.status, 0) << r.err;
  expect_same_synchronisation(json(dir_ / "sim/summary.json")["sync_error_mm"],
                              json(dir_ / "run/summary.json")["sync_error_mm"]);
  const auto rt = json(dir_ / "run/runtime.json");
  EXPECT_EQ(rt["mode"], "cell link");
  const auto& host = rt["feedback_elsewhere"]["host"];
  ASSERT_TRUE(host.is_object()) << rt.dump();
  EXPECT_EQ(host["releases"], rt["feedback_elsewhere"]["counters_sent"]);
  EXPECT_EQ(host["execution"]["count"], host["releases"]);
}

TEST_F(CellLink, TheThesisPlacementRunsVisionAndFeedbackInProcessesOfTheirOwnAsTheSimulatorDoes) {
  const auto sim = run("simulate " + kFeedback + " --quiet --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto cell = serve(kFeedback);
  // Image analysis on the host, the path with the link, the feedback loop apart (fig. 3.13): the
  // only change from the two-process test is the placement file.
  auto ctl = controller(kFeedback, cell, {"--placement", workcell::test::source_dir() + "/placement/thesis.toml"});
  ASSERT_EQ(ctl->wait(), 0) << ctl->output() << slurp(dir_ / "run/summary.json");
  EXPECT_EQ(emulator_->wait(), 0) << emulator_->output();
  const auto a = json(dir_ / "sim/summary.json");
  const auto b = json(dir_ / "run/summary.json");
  expect_same_synchronisation(a["sync_error_mm"], b["sync_error_mm"]);
  EXPECT_EQ(b["status"], "ok") << b.dump();
  // What vision saw, and when the cycle heard of it, as in simulate.
  for (const char* k : {"observation", "camera", "detect_time_s", "observation_time_s", "interception"})
    EXPECT_EQ(b[k], a[k]) << k;
  const auto rt = json(dir_ / "run/runtime.json");
  const auto& v = rt["vision_elsewhere"];
  ASSERT_TRUE(v.is_object()) << rt.dump();
  EXPECT_GT(v["samples_sent"].get<int>(), 10 * rt["robot_states"].get<int>());  // every sensor state
  EXPECT_GT(v["awaited"].get<int>(), 0);
  EXPECT_EQ(rt["feedback_elsewhere"]["counters_sent"], rt["robot_states"]);
}

TEST_F(CellLink, WithoutACellTheRunStartsTheEmulatorAndRunsTheVisionOnAThreadOfItsOwn) {
  const auto sim = run("simulate " + kFeedback + " --quiet --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto r = run("run " + kFeedback + " --quiet --placement " + workcell::test::source_dir() +
                     "/placement/vision-thread.toml --out " + (dir_ / "run").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto a = json(dir_ / "sim/summary.json");
  const auto b = json(dir_ / "run/summary.json");
  expect_same_synchronisation(a["sync_error_mm"], b["sync_error_mm"]);
  EXPECT_EQ(b["observation"], a["observation"]);
  const auto rt = json(dir_ / "run/runtime.json");
  const auto& host = rt["vision_elsewhere"]["host"];
  ASSERT_TRUE(host.is_object()) << rt.dump();
  EXPECT_EQ(host["releases"], rt["vision_elsewhere"]["samples_sent"]);  // each sample released the task once
  EXPECT_EQ(host["execution"]["count"], host["releases"]);
}

TEST_F(CellLink, TheControllerAbortsAndSaysWhyWhenTheFeedbackProcessIsKilled) {
  const auto cell = serve(kFeedback);
  // Both processes started by hand, as on two machines: they meet on the session's topics.
  Background feedback(
      {"run", kFeedback, "--placement", kFeedbackProcess, "--process", "feedback", "--session", "killed_feedback"},
      dir_ / "feedback.log");
  auto ctl = controller(kFeedback, cell,
                        {"--placement", kFeedbackProcess, "--process", "controller", "--session", "killed_feedback"});
  std::this_thread::sleep_for(9s);  // synchronising
  feedback.kill_now();
  feedback.wait();
  EXPECT_EQ(ctl->wait(), 6) << ctl->output();  // aborted (docs/formats.md)
  EXPECT_EQ(emulator_->wait(), 0) << emulator_->output();
  const auto summary = json(dir_ / "run/summary.json");
  EXPECT_EQ(summary["status"], "aborted") << summary.dump();
  EXPECT_NE(summary["reason"].get<std::string>().find("feedback lost: no result from the feedback task for 4"),
            std::string::npos)
      << summary.dump();
  EXPECT_GE(json(dir_ / "run/runtime.json")["feedback_elsewhere"]["late_results"].get<int>(), 4);
}

TEST_F(CellLink, ABurstOfBadPacketsIsDroppedAndCountedAndTheMotionIsUnaffected) {
  const auto sim = run("simulate " + kFeedback + " --quiet --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  // What is under test is the decoder and the session, not this machine's scheduling: both sides
  // run at real-time priority where permitted, and the robot waits 8 periods before it holds. (In
  // CI this test's robot once faulted near the end of the cycle, most likely on the 2-period
  // command timeout while the virtual machine stalled; the summary's reason now names the fault.)
  const auto cell = serve(kFeedback, {"--fifo-priority", "85", "--command-timeout-periods", "8"});
  auto ctl = controller(kFeedback, cell, {"--chaos-packets", "10000", "--fifo-priority", "80"});
  const int status = ctl->wait();
  ASSERT_EQ(emulator_->wait(), 0);
  const auto log = emulator_->output();
  ASSERT_EQ(status, 0) << ctl->output() << slurp(dir_ / "run/summary.json") << slurp(dir_ / "run/runtime.json") << log;
  // The commands applied (one per robot period; a loaded machine may make the odd one late), every
  // bad packet dropped by its kind.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("\\(([0-9]+) robot periods; commands applied ([0-9]+)"))) << log;
  EXPECT_GE(std::stoi(m[2]), std::stoi(m[1]) - 5);
  ASSERT_TRUE(std::regex_search(log, m, std::regex("([0-9]+) datagrams, ([0-9]+) accepted"))) << log;
  EXPECT_EQ(std::stoi(m[1]) - std::stoi(m[2]), 10000) << log;
  for (const char* kind : {"malformed", "bad checksum", "wrong version", "duplicate"})
    EXPECT_TRUE(std::regex_search(log, std::regex("[1-9][0-9]* " + std::string(kind)))) << kind << ": " << log;
  const auto a = json(dir_ / "sim/summary.json")["sync_error_mm"];
  const auto b = json(dir_ / "run/summary.json")["sync_error_mm"];
  ASSERT_TRUE(b.is_object());
  for (const char* k : {"max", "rms", "mean"}) EXPECT_NEAR(b[k].get<double>(), a[k].get<double>(), 0.1) << k;
}

TEST_F(CellLink, TheRobotHoldsWithinTwoPeriodsWhenTheControllerIsKilledDuringSynchronisation) {
  const auto cell = serve(kFeedback);
  auto ctl = controller(kFeedback, cell);
  std::this_thread::sleep_for(9s);  // synchronisation runs from about 5.4 s to 15 s of the cycle
  ctl->kill_now();
  ctl->wait();
  ASSERT_EQ(emulator_->wait(), 0) << emulator_->output();
  const auto log = emulator_->output();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m,
                                std::regex("robot stopped in period ([0-9]+) .*last command applied in period "
                                           "([0-9]+): no valid command for 2 periods")))
      << log;
  // From the period after the last command the robot got no increment (it held); it reported the
  // fault as the third period opened: periods last + 1 and last + 2 had no valid command.
  const int stop = std::stoi(m[1]), last = std::stoi(m[2]);
  EXPECT_EQ(stop - last - 1, 2);
  EXPECT_GT(last, 5.4 / 0.0288);  // it was synchronising
}

TEST_F(CellLink, TheControllerAbortsAndSaysWhyWhenTheCellIsKilled) {
  const auto cell = serve(kFeedback);
  auto ctl = controller(kFeedback, cell);
  std::this_thread::sleep_for(9s);
  emulator_->kill_now();
  emulator_->wait();
  EXPECT_EQ(ctl->wait(), 6) << ctl->output();  // aborted
  const auto summary = json(dir_ / "run/summary.json");
  EXPECT_EQ(summary["status"], "aborted") << summary.dump();
  EXPECT_NE(summary["reason"].get<std::string>().find("link lost: no robot state"), std::string::npos);
  EXPECT_NE(json(dir_ / "run/runtime.json")["link_lost"], nullptr);
}

}  // namespace
}  // namespace workcell::test
