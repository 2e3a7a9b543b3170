#include "workcell/control/feedback_task.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "fake_ports.hpp"
#include "workcell/robot/kinematics.hpp"
#include "workcell/robot/model.hpp"

using namespace workcell;

namespace {

using control::CyclePhase;
using control::FeedbackSample;
using test_support::SetBoard;

constexpr double kPi = 3.14159265358979323846;

// The thesis's counter board and nominal model (appendix H), from the data directory.
const robot::RobotModel& thesis_puma() {
  static const robot::RobotModel m = robot::load_robot(robot::resolve_robot("puma560-thesis"));
  return m;
}

robot::Joints degrees(double a, double b, double c, double d, double e, double f) {
  robot::Joints q;
  q << a, b, c, d, e, f;
  return q * (kPi / 180.0);
}

control::FeedbackConfig config() {
  control::FeedbackConfig c;
  c.gains = {0.6, 0.4, 0.0};  // the thesis's PI (5.3.2)
  c.limits.max_output = 0.02;
  c.max_step = 1e-3;
  c.sample_period = 0.0288;
  c.engage_after = 0.0961;
  return c;
}

// A feedback task over a board preset at q0 (the arm holds there), and the cycle status it reads.
struct Rig {
  explicit Rig(const control::FeedbackConfig& c = config()) : cfg(c) {
    board.preset_at(thesis_puma(), q0);
    task.emplace(cfg, thesis_puma(), thesis_puma(), board, cycle);
  }
  double time(std::int64_t index) const { return static_cast<double>(index) * cfg.sample_period; }
  // Release k (at k·τ + jitter).
  void step(double jitter = 0.0) {
    task->step({k, time(k), time(k) + jitter});
    ++k;
  }
  // The path task's status, as of the next release.
  void publish(CyclePhase phase, std::optional<Vec3> part) {
    control::CycleStatus s;
    s.phase = phase;
    s.part = part;
    cycle.publish(s, time(k));
  }
  std::optional<FeedbackSample> output() const {
    const auto o = task->output().latest();
    if (!o) return std::nullopt;
    return o->value;
  }
  // Where the loop sees the tool (constant: the arm holds).
  Vec3 actual() {
    if (!seen_actual) seen_actual = task->measure();
    return *seen_actual;
  }
  // One release synchronising with the part `error` m ahead of the tool along x; returns the
  // sample published in it (the previous release's result).
  std::optional<FeedbackSample> synchronise(double error) {
    publish(CyclePhase::synchronise, actual() + Vec3(error, 0.0, 0.0));
    step();
    return output();
  }

  control::FeedbackConfig cfg;
  robot::Joints q0 = degrees(20.0, -40.0, 170.0, 10.0, -40.0, 30.0);
  SetBoard board;
  control::Channel<control::CycleStatus> cycle;
  std::optional<control::FeedbackTask> task;
  std::optional<Vec3> seen_actual;
  std::int64_t k = 0;
};

TEST(FeedbackTask, MeasuresThePostureTheCountersHold) {
  Rig rig;
  const robot::Kinematics kin(thesis_puma());
  const Vec3 at_q0 = kin.forward(rig.q0).position;
  EXPECT_LT((rig.task->measure() - at_q0).norm(), 1.5e-3);  // counter quantisation only
  // Moved since the preset, wrist included (the coupling turns the joint-5 and -6 encoders).
  const robot::Joints q1 = degrees(35.0, -30.0, 160.0, 60.0, -10.0, -20.0);
  rig.board.move_to(thesis_puma(), q1);
  const Vec3 at_q1 = kin.forward(q1).position;
  ASSERT_GT((at_q1 - at_q0).norm(), 0.05);
  EXPECT_LT((rig.task->measure() - at_q1).norm(), 1.5e-3);
}

TEST(FeedbackTask, NeedsEncoders) {
  robot::RobotModel no_encoders = thesis_puma();
  no_encoders.encoders.reset();
  SetBoard board;
  board.preset_at(thesis_puma(), robot::Joints::Zero());
  control::Channel<control::CycleStatus> cycle;
  EXPECT_THROW({ control::FeedbackTask task(config(), no_encoders, thesis_puma(), board, cycle); },
               std::invalid_argument);
}

TEST(FeedbackTask, PublishesAReleasesResultAtTheNextRelease) {
  Rig rig;
  rig.publish(CyclePhase::intercept, Vec3(0.1, 0.2, 0.3));
  const std::vector<double> jitter = {0.0, 0.003, 0.001, 0.0, 0.005};
  rig.task->step({0, 0.0, jitter[0]});
  EXPECT_FALSE(rig.task->output().latest());  // computed, not yet published
  for (std::int64_t k = 1; k < static_cast<std::int64_t>(jitter.size()); ++k) {
    const double t = rig.time(k) + jitter[static_cast<std::size_t>(k)];
    rig.task->step({k, rig.time(k), t});
    const auto o = rig.task->output().latest();
    ASSERT_TRUE(o);
    EXPECT_EQ(o->sequence, static_cast<std::uint64_t>(k));
    EXPECT_DOUBLE_EQ(o->time, t);  // published now …
    // … what was measured at the previous release's actual time.
    EXPECT_DOUBLE_EQ(o->value.measured_at, rig.time(k - 1) + jitter[static_cast<std::size_t>(k - 1)]);
  }
}

TEST(FeedbackTask, InactiveOutsideSynchronisation) {
  Rig rig;
  const Vec3 far_part = rig.actual() + Vec3(0.05, 0.0, 0.0);
  for (const auto phase :
       {CyclePhase::idle, CyclePhase::acquire, CyclePhase::analyse, CyclePhase::wait, CyclePhase::intercept,
        CyclePhase::transition, CyclePhase::ret, CyclePhase::done, CyclePhase::refused, CyclePhase::aborted}) {
    for (int i = 0; i < 8; ++i) {
      rig.publish(phase, far_part);
      rig.step();
    }
    rig.step();  // publishes the last of them
    const auto o = rig.output();
    ASSERT_TRUE(o);
    EXPECT_FALSE(o->active) << control::to_string(phase);
    EXPECT_EQ(o->output, 0.0) << control::to_string(phase);
  }
  // Synchronising without a part to measure against: nothing to close the loop on.
  for (int i = 0; i < 8; ++i) {
    rig.publish(CyclePhase::synchronise, std::nullopt);
    rig.step();
  }
  rig.step();
  ASSERT_TRUE(rig.output());
  EXPECT_FALSE(rig.output()->active);
}

// The measurement time of the first active sample after synchronisation starts at release `start`.
std::optional<double> first_active(Rig& rig, std::int64_t start) {
  for (int i = 0; i < 6; ++i) {
    rig.publish(CyclePhase::intercept, rig.actual());
    rig.step();
  }
  rig.k = start;
  for (int i = 0; i < 12; ++i) {
    const auto o = rig.synchronise(0.001);
    if (o && o->active) return o->measured_at;
  }
  return std::nullopt;
}

TEST(FeedbackTask, EngagesEngageAfterSynchronisationStarts) {
  {
    Rig rig;  // τa = 96.1 ms after the start: the fourth sample (3 × 28.8 ms = 86.4 ms is too early)
    const auto t = first_active(rig, 10);
    ASSERT_TRUE(t);
    EXPECT_NEAR(*t, rig.time(14), 1e-12);
  }
  {
    auto c = config();
    c.engage_after = 3 * c.sample_period;  // exactly three samples: engaged at the third
    Rig rig(c);
    const auto t = first_active(rig, 10);
    ASSERT_TRUE(t);
    EXPECT_NEAR(*t, rig.time(13), 1e-12);
  }
  {
    auto c = config();
    c.engage_after = 0.0;  // at once
    Rig rig(c);
    const auto t = first_active(rig, 10);
    ASSERT_TRUE(t);
    EXPECT_NEAR(*t, rig.time(10), 1e-12);
  }
}

TEST(FeedbackTask, ActiveSampleCarriesTheError) {
  auto c = config();
  c.engage_after = 0.0;
  Rig rig(c);
  rig.synchronise(0.001);
  const auto o = rig.synchronise(0.001);
  ASSERT_TRUE(o && o->active);
  EXPECT_NEAR(o->error, 0.001, 1e-12);  // e_x = p_w − x_act
  EXPECT_NEAR((o->actual - rig.actual()).norm(), 0.0, 1e-12);
  // u[1] = K1·e = Kc (1 + τs/Ti) e (5.7), under the slew limit.
  EXPECT_NEAR(o->output, 0.6 * (1.0 + 0.0288 / 0.4) * 0.001, 1e-12);
}

TEST(FeedbackTask, OutputIsSlewLimited) {
  auto c = config();
  c.engage_after = 0.0;
  Rig rig(c);
  // 50 mm behind: the PID asks for its limit of 20 mm at once; the offset gets there 1 mm per sample.
  rig.synchronise(0.05);
  std::vector<double> outputs;
  for (int i = 0; i < 30; ++i) {
    const auto o = rig.synchronise(0.05);
    ASSERT_TRUE(o && o->active);
    outputs.push_back(o->output);
  }
  EXPECT_NEAR(outputs.front(), c.max_step, 1e-15);
  for (std::size_t i = 1; i < outputs.size(); ++i)
    EXPECT_LE(std::abs(outputs[i] - outputs[i - 1]), c.max_step + 1e-15) << i;
  EXPECT_NEAR(outputs[9], 10 * c.max_step, 1e-12);
  EXPECT_NEAR(outputs[19], c.limits.max_output, 1e-12);
  EXPECT_NEAR(outputs.back(), c.limits.max_output, 1e-12);
}

TEST(FeedbackTask, ResetWhenSynchronisationRestarts) {
  auto c = config();
  c.engage_after = 2 * c.sample_period;
  Rig rig(c);
  auto run = [&](int samples) {
    std::vector<double> out;
    for (int i = 0; i < samples + 4; ++i) {
      const auto o = rig.synchronise(0.001);
      if (o && o->active) out.push_back(o->output);
    }
    return out;
  };
  const auto first = run(10);
  ASSERT_GE(first.size(), 10u);
  // The integral action builds the offset up.
  EXPECT_GT(first.back(), first.front() + 1e-5);
  for (int i = 0; i < 5; ++i) {
    rig.publish(CyclePhase::ret, rig.actual() + Vec3(0.001, 0, 0));
    rig.step();
  }
  rig.step();
  ASSERT_TRUE(rig.output());
  EXPECT_FALSE(rig.output()->active);
  // The second synchronisation starts afresh: the same delay, the same outputs from zero.
  const auto second = run(10);
  ASSERT_EQ(second.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_NEAR(second[i], first[i], 1e-15) << i;
}

}  // namespace
