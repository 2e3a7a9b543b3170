#include "workcell/control/cycle_task.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "fake_ports.hpp"
#include "workcell/planning/registry.hpp"

using namespace workcell;

namespace {

using control::CyclePhase;
using control::Reason;
using control::VisionReport;
using test_support::RecordingPort;
using test_support::SetBelt;

// The belt moves 36 counts of 0.1 mm per τs = 28.8 ms: v_c = 0.125 m/s exactly, and one count per
// 0.8 ms, so releases jittered by multiples of 0.8 ms see whole counts.
constexpr double kTauS = 0.0288;
constexpr double kBeltSpeed = 0.125;
constexpr std::int64_t kCountsPerSample = 36;
constexpr double kCountTime = 0.0008;

// A cycle task on fakes, released once per τs.
struct Rig {
  explicit Rig(const control::CycleConfig& c = config(), std::unique_ptr<planning::PathModel> model = nullptr)
      : cycle_config(c) {
    if (!model) {
      const auto* type = planning::find_path_model("minimum-time");
      EXPECT_NE(type, nullptr);
      planning::PathSettings settings;
      settings.robot_speed = 0.2;
      model = type->make(settings, timing);
    }
    task = std::make_unique<control::CycleTask>(cycle_config, std::move(model), timing, port, belt, vision);
  }
  static control::CycleConfig config() {
    control::CycleConfig c;
    c.home = Vec3(0.21, 0.42, -0.05);
    return c;
  }
  // Release k at k·τs (+ jitter, s), with the belt where it is then when `moving`.
  void step(double jitter = 0.0, std::int64_t extra_counts = 0) {
    const double scheduled = static_cast<double>(k) * kTauS;
    belt.count = kCountsPerSample * k + extra_counts;
    task->step({k, scheduled, scheduled + jitter});
    ++k;
  }
  double now() const { return static_cast<double>(k) * kTauS; }  // the next release's time
  control::CycleStatus status() const { return task->status().latest().value().value; }
  // The part's target now, cell frame, from where it was observed.
  Vec3 part_now(const control::Observation& o) const {
    return o.position + Vec3(static_cast<double>(belt.count - o.belt_counts) * belt.resolution(), 0, 0);
  }
  void publish(VisionReport::Stage stage, std::optional<control::Observation> observation = std::nullopt) {
    report.stage = stage;
    report.observation = observation;
    vision.publish(report, now());
  }
  // Observed now at `position` (the next release's belt counts).
  control::Observation observe(const Vec3& position) const {
    control::Observation o;
    o.position = position;
    o.belt_counts = kCountsPerSample * k;
    o.capture_time = now();
    return o;
  }

  control::CycleConfig cycle_config;
  planning::ControllerTiming timing;
  RecordingPort port;
  SetBelt belt;
  control::Channel<VisionReport> vision;
  VisionReport report;
  std::unique_ptr<control::CycleTask> task;
  std::int64_t k = 0;
};

bool all_zero(const std::vector<plant::AlterCounts>& sent) {
  for (const auto& c : sent)
    if (c != plant::AlterCounts{}) return false;
  return true;
}

TEST(CycleTask, IdleUntilAVisionReport) {
  Rig rig;
  for (int i = 0; i < 20; ++i) {
    rig.step();
    EXPECT_EQ(rig.task->phase(), CyclePhase::idle);
    EXPECT_EQ(rig.status().phase, CyclePhase::idle);
    EXPECT_FALSE(rig.status().part);
  }
  EXPECT_EQ(rig.port.sent.size(), 20u);  // one increment per sample, all zero: the robot holds
  EXPECT_TRUE(all_zero(rig.port.sent));
  EXPECT_EQ(rig.status().command, rig.cycle_config.home);
  EXPECT_FALSE(rig.task->events().detect_time);

  rig.report.detect_time = 0.55;
  rig.publish(VisionReport::Stage::detected);
  rig.step();
  EXPECT_EQ(rig.task->phase(), CyclePhase::acquire);
  ASSERT_TRUE(rig.task->events().detect_time);
  EXPECT_DOUBLE_EQ(*rig.task->events().detect_time, 0.55);
}

TEST(CycleTask, WholeCycle) {
  Rig rig;
  std::vector<CyclePhase> phases{CyclePhase::idle};
  auto record = [&] {
    if (rig.task->phase() != phases.back()) phases.push_back(rig.task->phase());
  };
  for (int i = 0; i < 3; ++i) {
    rig.step();
    record();
  }
  rig.report.detect_time = rig.now() - 0.001;
  rig.publish(VisionReport::Stage::detected);
  for (int i = 0; i < 3; ++i) {
    rig.step();
    record();
  }
  rig.report.frames_taken = 3;
  rig.publish(VisionReport::Stage::acquired);
  for (int i = 0; i < 3; ++i) {
    rig.step();
    record();
  }
  EXPECT_EQ(rig.task->phase(), CyclePhase::analyse);
  EXPECT_TRUE(all_zero(rig.port.sent));  // scheme 1: the robot waits at home until the analysis

  const auto obs = rig.observe(Vec3(-0.74, 0.50, -0.20));
  rig.publish(VisionReport::Stage::analysed, obs);
  const double analysed_at = rig.now();
  int synchronised = 0;
  for (int i = 0; i < 3000 && rig.task->phase() != CyclePhase::done; ++i) {
    rig.step();
    record();
    const auto st = rig.status();
    ASSERT_TRUE(st.part);
    EXPECT_NEAR((*st.part - rig.part_now(obs)).norm(), 0.0, 1e-12);
    if (st.phase == CyclePhase::synchronise) {
      // (4.12): the command leads the part by v_c·τa.
      const Vec3 lead(kBeltSpeed * rig.timing.total_delay, 0, 0);
      EXPECT_NEAR((st.command - (rig.part_now(obs) + lead)).norm(), 0.0, 1e-9) << "release " << rig.k - 1;
      ++synchronised;
    }
    // What reached the robot is the command, to half a quantum per axis.
    EXPECT_LE((rig.port.total() + rig.cycle_config.home - st.command).cwiseAbs().maxCoeff(), 0.5e-5 + 1e-12);
  }
  EXPECT_EQ(phases,
            (std::vector<CyclePhase>{CyclePhase::idle, CyclePhase::acquire, CyclePhase::analyse, CyclePhase::intercept,
                                     CyclePhase::synchronise, CyclePhase::ret, CyclePhase::done}));
  EXPECT_GT(synchronised, 100);
  // Back home, exactly (the return move lands on it).
  EXPECT_NEAR((rig.status().command - rig.cycle_config.home).norm(), 0.0, 1e-12);

  const auto& ev = rig.task->events();
  EXPECT_FALSE(ev.refusal);
  EXPECT_FALSE(ev.abort_reason);
  EXPECT_FALSE(ev.fault);
  ASSERT_TRUE(ev.detect_time && ev.observation_time && ev.track_start_time && ev.interception_command_time &&
              ev.return_time && ev.done_time);
  EXPECT_DOUBLE_EQ(*ev.detect_time, rig.report.detect_time);
  EXPECT_DOUBLE_EQ(*ev.observation_time, analysed_at);
  EXPECT_DOUBLE_EQ(*ev.track_start_time, analysed_at);
  EXPECT_LT(*ev.track_start_time, *ev.interception_command_time);
  EXPECT_LT(*ev.interception_command_time, *ev.return_time);
  EXPECT_LT(*ev.return_time, *ev.done_time);
  // The interception ended inside the envelope, and synchronisation ended at its downstream limit.
  ASSERT_TRUE(ev.interception_command);
  EXPECT_GT(ev.interception_command->x(), rig.cycle_config.envelope.upstream_limit);
  EXPECT_LT(ev.interception_command->x(), rig.cycle_config.envelope.downstream_limit);
  EXPECT_EQ(ev.clipped_samples, 0);
  // Not asked to orient the effector: it never turns.
  for (const auto& c : rig.port.sent) EXPECT_EQ(c.rotation, 0);
}

TEST(CycleTask, TurnsTheEffectorToThePartWhileTrackingItAndBackOnReturn) {
  auto config = Rig::config();
  config.orient_effector = true;
  config.rotation_speed = 1.5;  // rad/s: 43.2 mrad a sample, under the port's 50
  Rig rig(config);
  control::Channel<control::TargetOffset> offset;
  rig.task->attach_target_offset(offset);
  rig.report.detect_time = rig.now();
  rig.publish(VisionReport::Stage::detected);
  rig.step();
  auto obs = rig.observe(Vec3(-0.74, 0.50, -0.20));
  obs.theta = 0.6;
  rig.publish(VisionReport::Stage::analysed, obs);
  EXPECT_EQ(rig.status().command_rotation, 0.0);  // nothing to turn to before the analysis
  const double step = config.rotation_speed * kTauS;
  double previous = 0.0, correction = 0.0;
  int turned = 0, corrected = 0;
  for (int i = 0; i < 3000 && rig.task->phase() != CyclePhase::done; ++i) {
    rig.step();
    const auto st = rig.status();
    ASSERT_TRUE(std::isfinite(st.command_rotation));
    // Rate-limited: never a jump, never over the port's limit.
    EXPECT_LE(std::abs(st.command_rotation - previous), step + 1e-12);
    EXPECT_LE(std::abs(rig.port.sent.back().rotation) * rig.port.rotation_quantum(), rig.port.max_rotation_increment());
    EXPECT_LE(std::abs(rig.port.total_rotation() - st.command_rotation), 0.5e-5 + 1e-12);
    previous = st.command_rotation;
    if (st.phase == CyclePhase::synchronise) {
      // Turned to θ by the time it synchronises; then the drift task's Δθ (0.05 rad) after a while.
      EXPECT_NEAR(st.command_rotation, obs.theta + correction, correction > 0 && corrected < 2 ? step : 1e-12);
      if (correction > 0) ++corrected;
      if (++turned == 50) {
        correction = 0.05;
        offset.publish({Vec3::Zero(), correction}, rig.now());
      }
    }
  }
  EXPECT_GT(corrected, 50);
  EXPECT_EQ(rig.task->phase(), CyclePhase::done);
  // Back at the home rotation, the increments summing to zero.
  EXPECT_NEAR(rig.status().command_rotation, 0.0, 1e-12);
  EXPECT_NEAR(rig.port.total_rotation(), 0.0, 1e-12);
  EXPECT_EQ(rig.task->events().clipped_samples, 0);
}

class BeltSpeed : public ::testing::TestWithParam<int> {};

TEST_P(BeltSpeed, MeasuredOverTheActualReleaseTimes) {
  // Releases start late by 0 … 9 counts' time (0.8 ms each); the belt is where it is at the actual
  // time. Over the actual times the speed is exactly v_c; over the scheduled ones it is not.
  auto config = Rig::config();
  config.belt.window = GetParam();
  Rig rig(config);
  const std::vector<int> jitter = {0, 5, 1, 7, 2, 9, 3, 0, 6, 4, 8, 1, 1, 9, 0};
  std::vector<std::int64_t> counts;
  bool scheduled_would_differ = false;
  for (std::size_t i = 0; i < jitter.size(); ++i) {
    rig.step(jitter[i] * kCountTime, jitter[i]);
    counts.push_back(rig.belt.count);
    const double v = rig.status().belt_speed;
    if (i == 0) {
      EXPECT_EQ(v, 0.0);  // one reading: no speed yet
      continue;
    }
    EXPECT_NEAR(v, kBeltSpeed, 1e-9) << "release " << i;
    // The same counts over the scheduled times.
    const std::size_t from = i >= static_cast<std::size_t>(config.belt.window) ? i - config.belt.window : 0;
    const double v_scheduled =
        static_cast<double>(counts[i] - counts[from]) * rig.belt.resolution() / (static_cast<double>(i - from) * kTauS);
    if (std::abs(v_scheduled - kBeltSpeed) > 1e-3) scheduled_would_differ = true;
  }
  EXPECT_TRUE(scheduled_would_differ);
}

INSTANTIATE_TEST_SUITE_P(Windows, BeltSpeed, ::testing::Values(1, 4));

TEST(CycleTask, RefusesAPartThatCanOnlyBeMetDownstream) {
  Rig rig;
  rig.step();
  rig.step();
  rig.publish(VisionReport::Stage::analysed, rig.observe(Vec3(0.55, 0.50, -0.20)));
  for (int i = 0; i < 20; ++i) rig.step();
  EXPECT_EQ(rig.task->phase(), CyclePhase::refused);
  const auto& ev = rig.task->events();
  ASSERT_TRUE(ev.refusal);
  EXPECT_EQ(ev.refusal->code, Reason::Code::beyond_downstream_limit);
  EXPECT_GT(ev.refusal->values[0], ev.refusal->values[1]);  // x_meet beyond the limit
  EXPECT_DOUBLE_EQ(ev.refusal->values[1], rig.cycle_config.envelope.downstream_limit);
  EXPECT_FALSE(ev.track_start_time);
  EXPECT_TRUE(all_zero(rig.port.sent));  // refused before moving
}

TEST(CycleTask, WaitsForAPartThatCouldOnlyBeMetUpstream) {
  Rig rig;
  rig.step();
  rig.publish(VisionReport::Stage::analysed, rig.observe(Vec3(-1.60, 0.50, -0.20)));
  rig.step();
  EXPECT_EQ(rig.task->phase(), CyclePhase::wait);
  while (rig.task->phase() == CyclePhase::wait && rig.k < 1000) rig.step();
  EXPECT_EQ(rig.task->phase(), CyclePhase::intercept);
  // Held until then: only the last increment (the first of the interception) moved the robot.
  ASSERT_GE(rig.port.sent.size(), 2u);
  EXPECT_TRUE(all_zero(std::vector<plant::AlterCounts>(rig.port.sent.begin(), rig.port.sent.end() - 1)));
  EXPECT_NE(rig.port.sent.back(), (plant::AlterCounts{}));
  ASSERT_TRUE(rig.task->events().track_start_time);
  EXPECT_DOUBLE_EQ(*rig.task->events().track_start_time, static_cast<double>(rig.k - 1) * kTauS);
}

TEST(CycleTask, VisionRefusal) {
  Rig rig;
  rig.step();
  rig.publish(VisionReport::Stage::detected);
  rig.step();
  rig.report.refusal = vision::RefusalReason::too_noisy;
  rig.publish(VisionReport::Stage::refused);
  rig.step();
  EXPECT_EQ(rig.task->phase(), CyclePhase::refused);
  const auto& ev = rig.task->events();
  ASSERT_TRUE(ev.refusal);
  EXPECT_EQ(ev.refusal->code, Reason::Code::vision);
  EXPECT_EQ(ev.refusal->vision, vision::RefusalReason::too_noisy);
  for (int i = 0; i < 5; ++i) rig.step();
  EXPECT_EQ(rig.task->phase(), CyclePhase::refused);
  EXPECT_TRUE(all_zero(rig.port.sent));
}

TEST(CycleTask, RecordsARobotFault) {
  Rig rig;
  rig.step();
  rig.publish(VisionReport::Stage::analysed, rig.observe(Vec3(-0.60, 0.50, -0.20)));
  for (int i = 0; i < 5; ++i) rig.step();
  ASSERT_EQ(rig.task->phase(), CyclePhase::intercept);
  EXPECT_FALSE(rig.task->events().fault);
  rig.port.fault = true;
  rig.step();
  ASSERT_TRUE(rig.task->events().fault);
  EXPECT_EQ(rig.task->events().fault->code, Reason::Code::robot_fault);
}

TEST(CycleTask, ABeltRunningBackwardsWhileFollowingThePartAbortsTheCycle) {
  Rig rig;
  rig.step();
  rig.publish(VisionReport::Stage::analysed, rig.observe(Vec3(-0.60, 0.50, -0.20)));
  while (rig.task->phase() != CyclePhase::synchronise && rig.k < 1000) rig.step();
  ASSERT_EQ(rig.task->phase(), CyclePhase::synchronise);
  // From here on the belt runs back as fast as it ran forward: two samples' counts less each time.
  std::int64_t back = 0;
  rig.step(0.0, back -= 2 * kCountsPerSample);
  ASSERT_TRUE(rig.task->events().abort_reason);
  EXPECT_EQ(rig.task->events().abort_reason->code, Reason::Code::belt_reversed);
  EXPECT_NEAR(rig.task->events().abort_reason->values[0], -kBeltSpeed, 1e-12);
  EXPECT_FALSE(rig.task->events().refusal);
  EXPECT_EQ(rig.task->phase(), CyclePhase::ret);
  while (rig.task->phase() == CyclePhase::ret && rig.k < 2000) rig.step(0.0, back -= 2 * kCountsPerSample);
  EXPECT_EQ(rig.task->phase(), CyclePhase::aborted);
  EXPECT_NEAR((rig.status().command - rig.cycle_config.home).norm(), 0.0, 1e-12);  // back home
}

// Moves the command upstream at 0.2 m/s and refuses its plan at the sixth sample, as the
// jerk-limited model does when a re-plan for a new belt speed would take a joint past its limit.
class RefusingMidway final : public planning::PathModel {
 public:
  std::string_view name() const override { return "refusing-midway"; }
  void reset() override { k_ = 0; }
  planning::PathStep step(const planning::PathInput&) override {
    planning::PathStep out;
    out.predicted_intercept_time = 1.0;
    if (++k_ > 5)
      out.refusal = planning::Refusal{planning::Refusal::Code::joint_limit, {3.0, 0.0, 0.45, 0.4, 0.3}};
    else
      out.increment = Vec3(-0.2 * kTauS, 0, 0);
    return out;
  }
  std::vector<std::pair<std::string, double>> parameters() const override { return {}; }

 private:
  int k_ = 0;
};

TEST(CycleTask, APlanRefusedAfterTheRobotMovedAbortsIntoAReturnWithoutAJump) {
  Rig rig(Rig::config(), std::make_unique<RefusingMidway>());
  rig.step();
  rig.publish(VisionReport::Stage::analysed, rig.observe(Vec3(-0.60, 0.50, -0.20)));
  std::vector<Vec3> command{rig.status().command};
  std::size_t aborted_at = 0;  // the sample whose plan was refused
  while (rig.task->phase() != CyclePhase::aborted && rig.k < 2000) {
    rig.step();
    command.push_back(rig.status().command);
    if (rig.task->phase() == CyclePhase::ret && aborted_at == 0) aborted_at = command.size() - 1;
  }
  ASSERT_EQ(rig.task->phase(), CyclePhase::aborted);
  const auto& ev = rig.task->events();
  EXPECT_FALSE(ev.refusal);
  ASSERT_TRUE(ev.abort_reason);
  EXPECT_EQ(ev.abort_reason->code, Reason::Code::path);
  EXPECT_NE(control::describe(*ev.abort_reason).find("joint 3"), std::string::npos)
      << control::describe(*ev.abort_reason);
  // From 0.2 m/s upstream to the way home, the command's velocity changes by no more than the
  // return move's acceleration allows in a sample: the abort does not stop it dead.
  ASSERT_GT(aborted_at, 5u);
  const double most = rig.cycle_config.return_move.acceleration * kTauS * kTauS;
  for (std::size_t k = aborted_at - 3; k < aborted_at + 10; ++k)
    EXPECT_LE((command[k] - 2 * command[k - 1] + command[k - 2]).norm(), most * (1 + 1e-9)) << k;
  EXPECT_NEAR((rig.status().command - rig.cycle_config.home).norm(), 0.0, 1e-12);  // back home
}

TEST(CycleTask, ABeltRunningBackwardsWhenThePartIsKnownRefusesTheCycle) {
  Rig rig;
  rig.step();
  rig.step(0.0, -2 * kCountsPerSample);  // the belt already runs back when the analysis arrives
  rig.publish(VisionReport::Stage::analysed, rig.observe(Vec3(-0.60, 0.50, -0.20)));
  rig.step(0.0, -4 * kCountsPerSample);
  ASSERT_TRUE(rig.task->events().refusal);
  EXPECT_EQ(rig.task->events().refusal->code, Reason::Code::belt_reversed);
  EXPECT_EQ(rig.task->phase(), CyclePhase::refused);
  EXPECT_FALSE(rig.task->events().track_start_time);
  EXPECT_TRUE(all_zero(rig.port.sent));  // the robot never moved
  EXPECT_NE(control::describe(*rig.task->events().refusal).find("the belt ran backwards (-125.0 mm/s"),
            std::string::npos);
}

TEST(CycleTask, NeverSendsANonFiniteIncrement) {
  // The feedback offset is added to the synchronisation increments (5.8); a NaN there must not
  // reach the robot.
  Rig rig;
  control::Channel<control::FeedbackSample> feedback;
  rig.task->attach_feedback(feedback);
  rig.step();
  const auto obs = rig.observe(Vec3(-0.60, 0.50, -0.20));
  rig.publish(VisionReport::Stage::analysed, obs);
  while (rig.task->phase() != CyclePhase::synchronise && rig.k < 1000) rig.step();
  ASSERT_EQ(rig.task->phase(), CyclePhase::synchronise);
  rig.step();

  // A finite offset shifts the command by itself.
  control::FeedbackSample f;
  f.active = true;
  f.output = 0.002;
  feedback.publish(f, rig.now());
  rig.step();
  const Vec3 lead(kBeltSpeed * rig.timing.total_delay, 0, 0);
  EXPECT_NEAR((rig.status().command - (rig.part_now(obs) + lead + Vec3(0.002, 0, 0))).norm(), 0.0, 1e-9);
  EXPECT_FALSE(rig.task->events().fault);

  const Vec3 before = rig.status().command;
  const auto sent_before = rig.port.total();
  f.output = std::numeric_limits<double>::quiet_NaN();
  feedback.publish(f, rig.now());
  rig.step();
  ASSERT_TRUE(rig.task->events().fault);
  EXPECT_EQ(rig.task->events().fault->code, Reason::Code::command_not_finite);
  EXPECT_EQ(rig.port.sent.back(), (plant::AlterCounts{}));  // the robot holds
  EXPECT_EQ(rig.port.total(), sent_before);
  EXPECT_EQ(rig.status().command, before);
  EXPECT_TRUE(all_finite(rig.status().command));
}

}  // namespace
