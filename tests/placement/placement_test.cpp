// The placement file: what it may say, and every mistake named by file, line and key.
#include "workcell/placement/placement.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/paths.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::placement {
namespace {

const std::filesystem::path kSource = workcell::test::source_dir();

control::ControllerConfig controller(bool feedback) {
  const auto file = kSource / (feedback ? "scenarios/thesis-cell-feedback.toml" : "scenarios/thesis-cell-100.toml");
  return sim::load_scenario(file).controller;
}

// The message of the config::Error that `f` throws, "" when it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const config::Error& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kTwoProcesses = R"(
[dds]
domain_id = 7

[[process]]
name = "controller"

[[process.thread]]
name = "link"
tasks = ["vision", "cycle"]
fifo_priority = 80
cpus = [1]

[[process]]
name = "feedback"

[[process.thread]]
name = "feedback"
tasks = ["feedback"]
period_ms = 28.8
)";

TEST(Placement, ReadsProcessesThreadsTasksAndScheduling) {
  const auto p = parse(kTwoProcesses, "two.toml");
  EXPECT_EQ(p.dds_domain, 7u);
  ASSERT_EQ(p.processes.size(), 2u);
  EXPECT_EQ(p.processes[0].name, "controller");
  const auto& link = p.processes[0].threads.at(0);
  EXPECT_EQ(link.tasks, (std::vector<std::string>{"vision", "cycle"}));
  EXPECT_EQ(link.fifo_priority, 80);
  EXPECT_EQ(link.cpus, std::vector<int>{1});
  EXPECT_NEAR(*p.processes[1].threads.at(0).period, 0.0288, 1e-12);
  EXPECT_EQ(process_index(p, "feedback"), 1u);
  EXPECT_THROW(process_index(p, "vision"), std::invalid_argument);
}

TEST(Placement, ResolvesWhereEachTaskRuns) {
  const auto p = parse(kTwoProcesses, "two.toml");
  const auto layout = resolve(p, controller(true));
  EXPECT_EQ(layout.cycle, (Site{0, 0}));
  EXPECT_EQ(layout.vision, layout.cycle);
  ASSERT_TRUE(layout.feedback);
  EXPECT_EQ(*layout.feedback, (Site{1, 0}));
  EXPECT_TRUE(layout.feedback_elsewhere());
  // Without the loop in the scenario, the feedback process has nothing to run.
  EXPECT_FALSE(resolve(p, controller(false)).feedback_elsewhere());
  EXPECT_FALSE(resolve(single_thread(), controller(true)).feedback_elsewhere());
}

TEST(Placement, TheShippedFilesResolveAgainstTheFeedbackScenario) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "placement")) {
    SCOPED_TRACE(entry.path().string());
    const auto p = load(entry.path());
    EXPECT_NO_THROW(resolve(p, controller(true)));
    ++files;
  }
  EXPECT_GE(files, 3);
}

TEST(Placement, ErrorsNameTheFileLineAndKey) {
  // A priority outside SCHED_FIFO's range, a CPU that is no whole number, a process declared twice.
  const auto e = error_of([] {
    parse(R"([[process]]
name = "a"
[[process.thread]]
name = "t"
tasks = ["cycle"]
fifo_priority = 100
cpus = [0.5]
[[process]]
name = "a"
[[process.thread]]
name = "u"
tasks = ["vision"]
)",
          "bad.toml");
  });
  EXPECT_NE(e.find("bad.toml:6: process[0].thread[0].fifo_priority"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.toml:7: process[0].thread[0].cpus"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.toml:9: process[1].name"), std::string::npos) << e;
  EXPECT_NE(e.find("declared twice"), std::string::npos) << e;

  EXPECT_NE(error_of([] { parse("[dds]\ndomain_id = 3\n", "empty.toml"); }).find("process"), std::string::npos);
  EXPECT_NE(error_of([] {
              parse("[[process]]\nname = \"a\"\n[[process.thread]]\nname = \"t\"\ntasks = []\n", "x");
            }).find("x:5: process[0].thread[0].tasks"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse("[[process]]\nname = \"a\"\nthreads = 1\n", "x"); }).find("unknown"),
            std::string::npos);
}

TEST(Placement, ResolveRefusesWhatCannotRun) {
  const auto cfg = controller(true);
  auto refused = [&](const char* text) { return error_of([&] { resolve(parse(text, "p.toml"), cfg); }); };
  const char* head = "[[process]]\nname = \"a\"\n[[process.thread]]\nname = \"t\"\n";
  // A task no controller has, and one placed twice.
  auto e = refused((std::string(head) + "tasks = [\"vision\", \"cycle\", \"feedback\", \"planner\"]\n"
                                        "[[process.thread]]\nname = \"u\"\ntasks = [\"cycle\"]\n")
                       .c_str());
  EXPECT_NE(e.find("p.toml:5: process[0].thread[0].tasks: unknown task \"planner\""), std::string::npos) << e;
  EXPECT_NE(e.find("p.toml:8: process[0].thread[1].tasks: task \"cycle\" is placed twice (first on line 5)"),
            std::string::npos)
      << e;
  // A task left out.
  e = refused((std::string(head) + "tasks = [\"vision\", \"cycle\"]\n").c_str());
  EXPECT_NE(e.find("task \"feedback\" is not placed"), std::string::npos) << e;
  // A period that is not the task's.
  e = refused((std::string(head) + "tasks = [\"vision\", \"cycle\", \"feedback\"]\nperiod_ms = 4\n").c_str());
  EXPECT_NE(e.find("p.toml:6: process[0].thread[0].period_ms: 4 ms is not the period of task \"cycle\" (28.8 ms"),
            std::string::npos)
      << e;
  // Vision and feedback away from the link thread, on one thread.
  e = refused((std::string(head) + "tasks = [\"cycle\"]\n[[process.thread]]\nname = \"v\"\n"
                                   "tasks = [\"vision\", \"feedback\"]\n")
                  .c_str());
  EXPECT_NE(e.find("p.toml:8: process[0].thread[1].tasks: tasks \"vision\" and \"feedback\" away from the thread of "
                   "\"cycle\" need a thread each"),
            std::string::npos)
      << e;
  // On a thread each, they may.
  const auto layout = resolve(parse((std::string(head) + "tasks = [\"cycle\"]\n[[process.thread]]\nname = \"v\"\n"
                                                         "tasks = [\"vision\"]\n[[process.thread]]\nname = \"f\"\n"
                                                         "tasks = [\"feedback\"]\n")
                                        .c_str(),
                                    "p.toml"),
                              cfg);
  EXPECT_TRUE(layout.vision_elsewhere());
  EXPECT_TRUE(layout.feedback_elsewhere());
  EXPECT_EQ(layout.vision, (Site{0, 1}));
}

}  // namespace
}  // namespace workcell::placement
