#include "workcell/control/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fake_ports.hpp"
#include "workcell/planning/registry.hpp"
#include "workcell/robot/kinematics.hpp"

using namespace workcell;

namespace {

using test_support::RecordingPort;
using test_support::ScriptedCamera;
using test_support::SetBelt;
using test_support::SetBoard;

const robot::RobotModel& thesis_puma() {
  static const robot::RobotModel m = robot::load_robot(robot::resolve_robot("puma560-thesis"));
  return m;
}

const robot::Joints& posture() {
  static const robot::Joints q = [] {
    robot::Joints j;
    j << 0.3, -0.7, 3.0, 0.2, -0.6, 0.5;
    return j;
  }();
  return q;
}

control::ControllerConfig with_feedback() {
  control::ControllerConfig c;
  control::FeedbackConfig f;
  f.gains = {0.6, 0.4, 0.0};
  f.limits.max_output = 0.02;
  f.sample_period = 0.0576;  // two τs: not the cycle task's period
  c.feedback = f;
  c.counter_model = thesis_puma();
  c.feedback_model = thesis_puma();
  return c;
}

struct Ports {
  Ports() { board.preset_at(thesis_puma(), posture()); }
  control::ControllerPorts get(bool encoders = true) { return {port, belt, camera, encoders ? &board : nullptr}; }
  RecordingPort port;
  SetBelt belt;
  ScriptedCamera camera;
  SetBoard board;
};

bool names(const std::vector<config::Issue>& issues, const std::string& key) {
  return std::any_of(issues.begin(), issues.end(), [&](const config::Issue& i) { return i.key == key; });
}

TEST(ControllerConfig, DefaultsAreValid) {
  EXPECT_TRUE(control::ControllerConfig{}.validate().empty());
  EXPECT_TRUE(with_feedback().validate().empty());
}

struct BadField {
  const char* what;
  std::function<void(control::ControllerConfig&)> spoil;
  std::string key;
};

class BadConfig : public ::testing::TestWithParam<BadField> {};

TEST_P(BadConfig, IssueNamesTheScenarioKey) {
  auto config = with_feedback();
  GetParam().spoil(config);
  const auto issues = config.validate();
  ASSERT_FALSE(issues.empty());
  EXPECT_TRUE(names(issues, GetParam().key)) << issues.front().key << ": " << issues.front().message;
  for (const auto& i : issues) {
    EXPECT_FALSE(i.key.empty());
    EXPECT_FALSE(i.message.empty());
  }

  Ports ports;
  try {
    control::Controller controller(config, ports.get());
    ADD_FAILURE() << "no config::Error";
  } catch (const config::Error& e) {
    EXPECT_TRUE(names(e.issues(), GetParam().key));
    EXPECT_EQ(e.issues().size(), issues.size());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fields, BadConfig,
    ::testing::Values(
        BadField{"robot_speed_zero", [](auto& c) { c.path.settings.robot_speed = 0.0; }, "path.robot_speed_mm_s"},
        BadField{"home_nan", [](auto& c) { c.cycle.home.y() = std::numeric_limits<double>::quiet_NaN(); },
                 "robot.home_mm"},
        BadField{"home_outside_envelope", [](auto& c) { c.cycle.home.x() = 0.7; }, "robot.home_mm"},
        BadField{"envelope_reversed",
                 [](auto& c) {
                   c.cycle.envelope.upstream_limit = 0.6;
                   c.cycle.envelope.downstream_limit = -0.6;
                 },
                 "envelope.downstream_limit_mm"},
        BadField{"feedback_without_counter_model", [](auto& c) { c.counter_model.reset(); }, "feedback.enabled"},
        BadField{"counter_model_without_encoders", [](auto& c) { c.counter_model->encoders.reset(); },
                 "feedback.enabled"},
        BadField{"feedback_without_model", [](auto& c) { c.feedback_model.reset(); }, "feedback.model"},
        BadField{"total_delay_mismatch", [](auto& c) { c.timing.total_delay = 0.2; }, "controller.total_delay_ms"},
        BadField{"speed_window_zero", [](auto& c) { c.cycle.belt.window = 0; }, "controller.speed_window_samples"},
        BadField{"feedback_period_zero", [](auto& c) { c.feedback->sample_period = 0.0; },
                 "feedback.sample_period_ms"}),
    [](const ::testing::TestParamInfo<BadField>& p) { return std::string(p.param.what); });

TEST(Controller, TasksInDataFlowOrderWithTheirPeriods) {
  Ports ports;
  {
    const control::Controller c(control::ControllerConfig{}, ports.get(false));
    const auto tasks = c.tasks();
    ASSERT_EQ(tasks.size(), 2u);
    EXPECT_EQ(tasks[0].task, c.vision());
    EXPECT_EQ(tasks[0].task->name(), "vision");
    EXPECT_EQ(tasks[0].period, 0.0);  // follows the belt: every executive step
    EXPECT_EQ(tasks[1].task, &c.cycle());
    EXPECT_EQ(tasks[1].task->name(), "cycle");
    EXPECT_DOUBLE_EQ(tasks[1].period, c.config().timing.sample_period);
    EXPECT_EQ(c.feedback(), nullptr);
  }
  {
    auto config = with_feedback();
    config.timing = {0.02, 0.05, 0.07};  // τs of its own
    const control::Controller c(config, ports.get());
    const auto tasks = c.tasks();
    ASSERT_EQ(tasks.size(), 3u);
    EXPECT_EQ(tasks[0].task->name(), "vision");
    EXPECT_EQ(tasks[0].period, 0.0);
    EXPECT_EQ(tasks[1].task->name(), "cycle");
    EXPECT_DOUBLE_EQ(tasks[1].period, 0.02);
    ASSERT_NE(c.feedback(), nullptr);
    EXPECT_EQ(tasks[2].task, c.feedback());
    EXPECT_EQ(tasks[2].task->name(), "feedback");
    EXPECT_DOUBLE_EQ(tasks[2].period, 0.0576);
  }
}

TEST(Controller, FeedbackNeedsTheEncoderBoard) {
  Ports ports;
  EXPECT_THROW(control::Controller c(with_feedback(), ports.get(false)), std::invalid_argument);
}

TEST(Controller, BuildsTheConfiguredPathModel) {
  Ports ports;
  auto config = control::ControllerConfig{};
  EXPECT_EQ(control::Controller(config, ports.get(false)).cycle().model().name(), "minimum-time");
  config.path.model = planning::find_path_model("reduced-torque");
  ASSERT_NE(config.path.model, nullptr);
  EXPECT_EQ(control::Controller(config, ports.get(false)).cycle().model().name(), "reduced-torque");
}

TEST(Controller, DelaysIgnoredZeroesTheModelsTiming) {
  auto config = control::ControllerConfig{};
  EXPECT_DOUBLE_EQ(config.model_timing().preparatory_delay, config.timing.preparatory_delay);
  config.path.delays = control::PathConfig::Delays::ignored;
  const auto t = config.model_timing();
  EXPECT_DOUBLE_EQ(t.sample_period, config.timing.sample_period);
  EXPECT_EQ(t.preparatory_delay, 0.0);
  EXPECT_EQ(t.total_delay, 0.0);
}

TEST(Controller, TasksTalkToTheGivenPorts) {
  Ports ports;
  const control::Controller c(with_feedback(), ports.get());
  const auto tasks = c.tasks();
  control::Task& vision = *tasks[0].task;
  control::Task& cycle = *tasks[1].task;
  control::Task& feedback = *tasks[2].task;

  // The cycle task streams to the robot port and measures the belt.
  ports.belt.count = 0;
  cycle.step({0, 0.0, 0.0});
  ASSERT_EQ(ports.port.sent.size(), 1u);
  ports.belt.count = 288;  // 28.8 mm in 28.8 ms
  cycle.step({1, 0.0288, 0.0288});
  EXPECT_EQ(ports.port.sent.size(), 2u);
  EXPECT_NEAR(c.cycle().status().latest()->value.belt_speed, 1.0, 1e-12);

  // The vision task polls the camera's detector and takes the frame; the cycle task hears of it.
  ports.camera.event = plant::CameraPort::DetectorEvent{0.05, 0.0};
  ports.camera.analysis.processing = {0.03};
  vision.step({0, 0.05, 0.05});
  EXPECT_EQ(ports.camera.first_frames, 1);
  EXPECT_EQ(c.vision()->frames(), 1);
  cycle.step({2, 0.0576, 0.0576});
  // The one frame is in: the newest report (latest-value channel) says acquired.
  EXPECT_EQ(c.cycle().phase(), control::CyclePhase::analyse);

  // The feedback task reads the encoder board.
  feedback.step({0, 0.0, 0.0});
  feedback.step({1, 0.0576, 0.0576});
  const auto f = c.feedback()->output().latest();
  ASSERT_TRUE(f);
  const Vec3 expected = robot::Kinematics(thesis_puma()).forward(posture()).position;
  EXPECT_LT((f->value.actual - expected).norm(), 1.5e-3);
}

TEST(Controller, AFeedbackTaskElsewhereIsNotBuiltAndItsResultsComeThroughTheInput) {
  Ports ports;
  control::Controller c(with_feedback(), ports.get(false), {.feedback = control::Site::elsewhere});  // no board here
  EXPECT_EQ(c.tasks().size(), 2u);
  EXPECT_EQ(c.feedback(), nullptr);
  ASSERT_NE(c.feedback_input(), nullptr);
  EXPECT_EQ(c.feedback_results(), c.feedback_input());
  // What the task elsewhere publishes is what the record and the path task read.
  control::FeedbackSample s;
  s.active = true;
  s.output = 2e-4;
  c.feedback_input()->publish(s, 0.1);
  ASSERT_TRUE(c.feedback_results()->latest());
  EXPECT_EQ(c.feedback_results()->latest()->value.output, 2e-4);

  // The same task, built on its own, reads a board and the cycle's status like the controller's.
  const auto task = control::make_feedback_task(with_feedback(), ports.board, c.cycle().status());
  EXPECT_EQ(task.name(), "feedback");
  EXPECT_THROW(control::make_feedback_task(control::ControllerConfig{}, ports.board, c.cycle().status()),
               std::invalid_argument);
  // Here, without the loop, there is no input to wire.
  control::Controller plain(control::ControllerConfig{}, ports.get(false), {.feedback = control::Site::elsewhere});
  EXPECT_EQ(plain.feedback_input(), nullptr);
  EXPECT_EQ(plain.feedback_results(), nullptr);
}

TEST(Controller, AVisionTaskElsewhereIsNotBuiltAndItsReportsComeThroughTheInput) {
  Ports ports;
  control::Controller c(control::ControllerConfig{}, ports.get(false), {.vision = control::Site::elsewhere});
  ASSERT_EQ(c.tasks().size(), 1u);
  EXPECT_EQ(c.tasks()[0].task->name(), "cycle");
  EXPECT_EQ(c.vision(), nullptr);
  ASSERT_NE(c.vision_input(), nullptr);
  EXPECT_EQ(&c.vision_reports(), c.vision_input());
  // The cycle task hears of a detection by the task elsewhere as by its own.
  control::Task& cycle = *c.tasks()[0].task;
  cycle.step({0, 0.0, 0.0});
  EXPECT_EQ(c.cycle().phase(), control::CyclePhase::idle);
  control::VisionReport detected;
  detected.detect_time = 0.01;
  c.vision_input()->publish(detected, 0.01);
  cycle.step({1, 0.0288, 0.0288});
  EXPECT_EQ(c.cycle().phase(), control::CyclePhase::acquire);
  EXPECT_EQ(ports.camera.first_frames, 0);  // nothing here reads the camera

  control::Controller here(control::ControllerConfig{}, ports.get(false));
  EXPECT_EQ(here.vision_input(), nullptr);
  EXPECT_EQ(&here.vision_reports(), &here.vision()->reports());
}

}  // namespace
