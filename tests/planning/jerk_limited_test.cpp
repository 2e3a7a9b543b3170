#include "workcell/planning/jerk_limited.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "workcell/geometry/units.hpp"
#include "workcell/planning/point_to_point.hpp"
#include "workcell/robot/model.hpp"

using workcell::Vec3;
using namespace workcell::planning;

namespace {

constexpr double kV = 0.2, kA = 1.0, kJ = 10.0;  // m/s, m/s², m/s³
const ControllerTiming kTiming{0.0288, 0.0673, 0.0961};

AxisLimits symmetric() { return {-kV, kV, kA, kJ}; }

// Rest to rest over a distance D (the classic 7-segment profile): with cruise at V and hold at A,
// T = D/V + V/A + A/J; without cruise but with hold, the peak vp solves D = vp·(vp/A + A/J) and
// T = 2·(vp/A + A/J); with neither, T = 4·(D/2J)^(1/3).
TEST(PlanToRest, RestToRestMatchesTheClosedForm) {
  const auto time_for = [](double d) { return plan_to_rest({-d, 0, 0}, symmetric()).duration(); };
  const double d_cruise = 0.5;
  EXPECT_NEAR(time_for(d_cruise), d_cruise / kV + kV / kA + kA / kJ, 1e-9);
  const double d_hold = 0.025;  // below V·(V/A + A/J) = 0.06 m, above 2A³/J² = 0.02 m
  const double vp = (-kA * kA / kJ + std::sqrt(std::pow(kA * kA / kJ, 2) + 4 * kA * d_hold)) / 2;
  EXPECT_NEAR(time_for(d_hold), 2 * (vp / kA + kA / kJ), 1e-9);
  const double d_short = 0.005;
  EXPECT_NEAR(time_for(d_short), 4 * std::cbrt(d_short / (2 * kJ)), 1e-9);
  // The other way is the mirror image.
  EXPECT_NEAR(plan_to_rest({d_cruise, 0, 0}, symmetric()).duration(), time_for(d_cruise), 1e-12);
}

TEST(PlanToRest, AnyStartEndsAtRestWithinTheLimits) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double offset = 0.15 * unit(rng);  // the target's own velocity: asymmetric bounds
    const AxisLimits l{-kV - offset, kV - offset, kA, kJ};
    const AxisState start{0.6 * unit(rng), l.min_velocity + (l.max_velocity - l.min_velocity) * (unit(rng) + 1) / 2,
                          kA * unit(rng)};
    const auto plan = plan_to_rest(start, l);
    const double t = plan.duration();
    const AxisState end = plan.at(start, t);
    ASSERT_NEAR(end.position, 0.0, 1e-9) << i;
    ASSERT_NEAR(end.velocity, 0.0, 1e-9) << i;
    ASSERT_NEAR(end.acceleration, 0.0, 1e-9) << i;
    for (const auto& seg : plan.segments) {
      ASSERT_GE(seg.duration, 0.0);
      ASSERT_LE(std::abs(seg.jerk), kJ);
    }
    // A start whose acceleration carries it past a bound even when ramped straight to 0 is brought
    // back from there: that much overshoot cannot be helped.
    const double coast = start.velocity + start.acceleration * std::abs(start.acceleration) / (2 * kJ);
    for (double s = 0; s < t; s += t / 200) {
      const AxisState at = plan.at(start, s);
      ASSERT_LE(at.velocity, std::max(l.max_velocity, coast) + 1e-9) << i;
      ASSERT_GE(at.velocity, std::min(l.min_velocity, coast) - 1e-9) << i;
      ASSERT_LE(std::abs(at.acceleration), kA + 1e-9) << i;
    }
  }
}

// The thesis cell's interception: the robot at rest at home, the part on the belt upstream.
struct Interception {
  std::vector<Vec3> command;  // p_r after each sample, from the start
  std::vector<double> remaining;
  int completed_at = -1;  // the sample that completed the interception
  int refused_at = -1;    // the sample whose plan was refused
  std::optional<Refusal> refusal;
  int plans_checked = 0;  // against the joint limits
};

Interception intercept(double belt_speed, int speed_change_at = -1, double new_belt_speed = 0.0,
                       const JerkLimitedConfig& config = {kV, kA, kJ, kTiming}) {
  JerkLimitedModel model(config);
  model.reset();
  PathInput in;
  in.command = Vec3(0.21, 0.42, -0.05);
  in.part = Vec3(-0.70, 0.50, -0.20);
  in.belt_speed = belt_speed;
  Interception run;
  run.command.push_back(in.command);
  for (int k = 0; k < 400; ++k) {
    if (k == speed_change_at) in.belt_speed = new_belt_speed;
    in.k = k;
    const PathStep st = model.step(in);
    run.plans_checked = model.plans_checked();
    if (st.refusal) {
      run.refused_at = k;
      run.refusal = st.refusal;
      break;
    }
    in.command += st.increment;
    in.part.x() += in.belt_speed * kTiming.sample_period;
    run.command.push_back(in.command);
    run.remaining.push_back(st.predicted_intercept_time);
    if (st.interception_completed) run.completed_at = k;
    if (run.completed_at >= 0 && k > run.completed_at + 5) break;
  }
  return run;
}

// Per-axis maxima of the command's finite differences over τs: velocity, acceleration, jerk.
std::array<double, 3> peak_differences(const std::vector<Vec3>& p) {
  const double ts = kTiming.sample_period;
  std::array<double, 3> peak{};
  for (std::size_t k = 3; k < p.size(); ++k) {
    const Vec3 d1 = p[k] - p[k - 1], d2 = d1 - (p[k - 1] - p[k - 2]);
    const Vec3 d3 = d2 - (p[k - 1] - 2 * p[k - 2] + p[k - 3]);
    peak[0] = std::max(peak[0], d1.cwiseAbs().maxCoeff() / ts);
    peak[1] = std::max(peak[1], d2.cwiseAbs().maxCoeff() / (ts * ts));
    peak[2] = std::max(peak[2], d3.cwiseAbs().maxCoeff() / (ts * ts * ts));
  }
  return peak;
}

TEST(JerkLimitedModel, FromRestStaysWithinVelocityAccelerationAndJerk) {
  const Interception run = intercept(0.1);
  ASSERT_GT(run.completed_at, 10);
  const auto peak = peak_differences(run.command);
  EXPECT_LE(peak[0], kV * (1 + 1e-9));
  EXPECT_LE(peak[1], kA * (1 + 1e-9));
  EXPECT_LE(peak[2], kJ * (1 + 1e-9));
  // It uses them: a time-optimal plan saturates each somewhere.
  EXPECT_GT(peak[0], 0.9 * kV);
  EXPECT_GT(peak[1], 0.9 * kA);
  EXPECT_GT(peak[2], 0.5 * kJ);
}

TEST(JerkLimitedModel, ReplanningFollowsTheFirstPlan) {
  // On a belt at constant speed each sample's plan is what is left of the last one (Bellman): the
  // time to go falls by τs per sample.
  const Interception run = intercept(0.1);
  for (int k = 1; k < run.completed_at; ++k)
    EXPECT_NEAR(run.remaining[k - 1] - run.remaining[k], kTiming.sample_period, 1e-6) << k;
}

TEST(JerkLimitedModel, ReachesThePartsPositionAndVelocityTogether) {
  const double vc = 0.1, ts = kTiming.sample_period;
  const Interception run = intercept(vc);
  ASSERT_GT(run.completed_at, 0);
  const int k = run.completed_at;
  // The last increments of the interception already move with the belt (MT's last one jumps
  // from V_r to v_c), and the command is where MT's synchronisation keeps it.
  for (int j = k - 1; j <= k + 3; ++j) {
    const Vec3 step = run.command[j + 1] - run.command[j];
    EXPECT_LT((step - Vec3(vc * ts, 0, 0)).norm(), 0.5 * kA * ts * ts) << j;
  }
  const Vec3 part_now(-0.70 + vc * ts * k, 0.50, -0.20);  // what sample k was given
  EXPECT_LT((run.command[k + 1] - part_now - Vec3(vc * kTiming.total_delay, 0, 0)).norm(), 1e-9);
}

TEST(JerkLimitedModel, BeltSpeedChangeIsAbsorbedWithinTheJerkLimit) {
  // The belt speeds up by 20 % half-way: the commanded acceleration changes by at most J·τs per
  // sample, and the robot still meets the part at the new speed.
  const Interception steady = intercept(0.1);
  const Interception run = intercept(0.1, steady.completed_at / 2, 0.12);
  ASSERT_GT(run.completed_at, 0);
  const auto peak = peak_differences(run.command);
  EXPECT_LE(peak[2], kJ * (1 + 1e-9));
  EXPECT_LE(peak[1], kA * (1 + 1e-9));
  const Vec3 last = run.command.back() - run.command[run.command.size() - 2];
  EXPECT_NEAR(last.x(), 0.12 * kTiming.sample_period, 1e-12);
}

TEST(JerkLimitedModel, LandsOnANoisyTargetSoonAfterTheNoiseFreeOne) {
  // The belt speed as the encoder measures it, jittering by ±1 mm/s from sample to sample, and the
  // part's position by ±0.1 mm: the landing tolerance stops the plan from chasing it.
  const Interception clean = intercept(0.1);
  JerkLimitedModel model({kV, kA, kJ, kTiming});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  PathInput in;
  in.command = Vec3(0.21, 0.42, -0.05);
  double belt_x = -0.70;
  int completed_at = -1;
  for (int k = 0; k < 400 && completed_at < 0; ++k) {
    in.k = k;
    in.belt_speed = 0.1 + 1e-3 * jitter(rng);
    in.part = Vec3(belt_x + 1e-4 * jitter(rng), 0.50, -0.20);
    const PathStep st = model.step(in);
    in.command += st.increment;
    belt_x += 0.1 * kTiming.sample_period;
    if (st.interception_completed) completed_at = k;
  }
  ASSERT_GT(completed_at, 0);
  EXPECT_LE(completed_at, clean.completed_at + 3);
  // On the part τa ahead, as MT's synchronisation puts it, to the noise.
  const Vec3 part_then(belt_x - 0.1 * kTiming.sample_period, 0.50, -0.20);
  EXPECT_LT((in.command - part_then - Vec3(0.1 * kTiming.total_delay, 0, 0)).norm(), 0.3e-3);
}

TEST(JerkLimitedModel, RefusesABeltAsFastAsTheRobot) {
  JerkLimitedModel model({kV, kA, kJ, kTiming});
  PathInput in;
  in.part = Vec3(-0.5, 0.5, -0.2);
  in.belt_speed = kV;
  const auto st = model.step(in);
  ASSERT_TRUE(st.refusal);
  EXPECT_EQ(st.refusal->code, Refusal::Code::belt_not_slower_than_robot);
  EXPECT_TRUE(st.increment.isZero());
  EXPECT_NE(describe(*st.refusal).find("200.0 mm/s"), std::string::npos);
}

TEST(JerkLimitedModel, ResetStartsAgainFromRest) {
  const Interception first = intercept(0.1);
  JerkLimitedModel model({kV, kA, kJ, kTiming});
  PathInput in;
  in.command = Vec3(0.21, 0.42, -0.05);
  in.part = Vec3(-0.70, 0.50, -0.20);
  in.belt_speed = 0.1;
  for (int k = 0; k < 5; ++k) model.step(in);
  model.reset();
  const Vec3 step = model.step(in).increment;
  EXPECT_LT((step - (first.command[1] - first.command[0])).norm(), 1e-15);
}

using workcell::robot::load_robot;
using workcell::robot::resolve_robot;

// The PUMA 560 of the thesis cell: Corke's arm with the flange and the gripper, right arm, elbow up, wrist flipped
// ("ruf").
workcell::robot::RobotModel puma() {
  auto model = load_robot(resolve_robot("puma560"));
  model.tool.position = Vec3(0, 0, 0.15625);
  return model;
}

JerkLimitedConfig checked(const workcell::robot::RobotModel& model) {
  JerkLimitedConfig config{kV, kA, kJ, kTiming};
  config.joint_limits = std::make_shared<JointLimitCheck>(model, workcell::robot::Configuration{true, true, true});
  return config;
}

// The first step of the thesis interception (home to a part at 100 mm/s) with the model's joint
// limits checked.
PathStep first_step(const workcell::robot::RobotModel& model) {
  JerkLimitedModel jl(checked(model));
  jl.reset();
  PathInput in;
  in.command = Vec3(0.21, 0.42, -0.05);
  in.part = Vec3(-0.70, 0.50, -0.20);
  in.belt_speed = 0.1;
  return jl.step(in);
}

TEST(JointLimitCheck, ThePumasLimitsAllowTheThesisInterception) {
  const auto step = first_step(puma());
  EXPECT_FALSE(step.refusal) << describe(*step.refusal);
  EXPECT_GT(step.increment.norm(), 0.0);
}

TEST(JointLimitCheck, AVelocityLimitThePlanExceedsIsRefusedNamingTheJoint) {
  // Joint 1 swings the tool along the belt at up to V_r = 200 mm/s over about 0.6 m of reach:
  // some 20 deg/s, over a 10 deg/s limit.
  auto model = puma();
  (*model.max_velocity)[0] = 10 * workcell::units::deg;
  const auto step = first_step(model);
  ASSERT_TRUE(step.refusal);
  EXPECT_EQ(step.refusal->code, Refusal::Code::joint_limit);
  EXPECT_EQ(step.refusal->values[0], 1.0);
  EXPECT_EQ(step.refusal->values[1], 0.0);
  EXPECT_GT(std::abs(step.refusal->values[2]), step.refusal->values[3]);
  EXPECT_EQ(step.increment, Vec3::Zero());
  EXPECT_NE(describe(*step.refusal).find("joint 1"), std::string::npos) << describe(*step.refusal);
  EXPECT_NE(describe(*step.refusal).find("velocity limit of 10.0 deg/s"), std::string::npos);
}

TEST(JointLimitCheck, ATorqueLimitThePlanExceedsIsRefusedNamingTheJoint) {
  // Joint 2 holds the arm up against gravity: tens of N·m (tests/sim's PumaCell), over 20 N·m.
  auto model = puma();
  auto& drive = (*model.drives)[1];
  drive.max_torque = 20.0 / std::abs(drive.gear_ratio);
  const auto step = first_step(model);
  ASSERT_TRUE(step.refusal);
  EXPECT_EQ(step.refusal->code, Refusal::Code::joint_limit);
  EXPECT_EQ(step.refusal->values[0], 2.0);
  EXPECT_EQ(step.refusal->values[1], 1.0);
  EXPECT_NEAR(step.refusal->values[3], 20.0, 1e-9);
  EXPECT_NE(describe(*step.refusal).find("joint 2"), std::string::npos) << describe(*step.refusal);
}

// Joint 3 at no more than 23 deg/s: the thesis interception at 100 mm/s needs 21.0 deg/s, but its
// re-plan when the belt slows to 50 mm/s half-way needs 25.2 (found by bisection on the limit).
workcell::robot::RobotModel slow_elbow() {
  auto model = puma();
  (*model.max_velocity)[2] = 23 * workcell::units::deg;
  return model;
}

TEST(JointLimitCheck, OnASteadyBeltOnlyTheFirstPlanIsChecked) {
  // Each later plan is what is left of the first (Bellman), which passed.
  const Interception run = intercept(0.1, -1, 0.0, checked(slow_elbow()));
  EXPECT_LT(run.refused_at, 0) << describe(*run.refusal);
  EXPECT_GT(run.completed_at, 10);
  EXPECT_EQ(run.plans_checked, 1);
}

TEST(JointLimitCheck, APlanForANewBeltSpeedIsCheckedAndRefusedWhenItExceedsALimit) {
  const Interception steady = intercept(0.1);
  const int change = steady.completed_at / 2;
  const Interception run = intercept(0.1, change, 0.05, checked(slow_elbow()));
  ASSERT_TRUE(run.refusal);
  EXPECT_EQ(run.refused_at, change);
  EXPECT_EQ(run.plans_checked, 2);
  EXPECT_EQ(run.refusal->code, Refusal::Code::joint_limit);
  EXPECT_EQ(run.refusal->values[0], 3.0);
  EXPECT_EQ(run.refusal->values[1], 0.0);
  EXPECT_NE(describe(*run.refusal).find("velocity limit of 23.0 deg/s"), std::string::npos) << describe(*run.refusal);
  // With the arm's own limits the same re-plan is checked and allowed.
  const Interception allowed = intercept(0.1, change, 0.05, checked(puma()));
  EXPECT_LT(allowed.refused_at, 0) << describe(*allowed.refusal);
  EXPECT_GT(allowed.completed_at, change);
  EXPECT_EQ(allowed.plans_checked, 2);
}

TEST(JointLimitCheck, ASpeedJitterWithinTheLandingToleranceMakesNoNewCheck) {
  // The measured belt speed, ±1 mm/s from sample to sample (under the 5 mm/s landing tolerance).
  JerkLimitedModel model(checked(puma()));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  PathInput in;
  in.command = Vec3(0.21, 0.42, -0.05);
  in.part = Vec3(-0.70, 0.50, -0.20);
  bool completed = false;
  for (int k = 0; k < 400 && !completed; ++k) {
    in.k = k;
    in.belt_speed = 0.1 + 1e-3 * jitter(rng);
    const PathStep st = model.step(in);
    ASSERT_FALSE(st.refusal) << describe(*st.refusal);
    in.command += st.increment;
    in.part.x() += 0.1 * kTiming.sample_period;
    completed = st.interception_completed;
  }
  EXPECT_TRUE(completed);
  EXPECT_EQ(model.plans_checked(), 1);
}

TEST(JointLimitCheck, APlanThatLeavesTheArmsReachIsRefusedWhereItLeaves) {
  // A part 1.1 m across the belt from the base: the PUMA reaches some 0.9 m. Its elbow, straightening
  // on the way, would first go over its velocity limit; here the limits are out of the way.
  auto model = puma();
  *model.max_velocity *= 100;
  for (auto& drive : *model.drives) drive.max_torque *= 100;
  JerkLimitedModel jl(checked(model));
  PathInput in;
  in.command = Vec3(0.21, 0.42, -0.05);
  in.part = Vec3(-0.70, 1.10, -0.20);
  in.belt_speed = 0.1;
  const PathStep step = jl.step(in);
  ASSERT_TRUE(step.refusal);
  EXPECT_EQ(step.refusal->code, Refusal::Code::unreachable);
  EXPECT_EQ(step.increment, Vec3::Zero());
  // The first point refused is on the way: beyond the home's y, short of the part's.
  EXPECT_GT(step.refusal->values[1], 0.42);
  EXPECT_LE(step.refusal->values[1], 1.10 + 1e-9);
  EXPECT_GT(step.refusal->values[3], 0.0);
  EXPECT_NE(describe(*step.refusal).find("no solution in its posture"), std::string::npos) << describe(*step.refusal);
  // And the check alone says so of a point that far.
  const auto excess = JointLimitCheck(puma(), {true, true, true}).check(Vec3(0, 1.5, 0), Vec3::Zero(), Vec3::Zero());
  ASSERT_TRUE(excess);
  EXPECT_EQ(excess->kind, JointLimitExcess::Kind::unreachable);
}

TEST(JointLimitCheck, JointVelocitiesMatchTheJacobian) {
  // An independent answer: q̇ from the positions the inverse kinematics give 1 ms apart.
  const auto model = puma();
  const workcell::robot::Kinematics kin(model);
  const Vec3 p(-0.2, 0.5, -0.2), v(-0.2, 0.05, 0.0);
  const workcell::robot::Mat3 down = (workcell::robot::Mat3() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  const workcell::robot::ConfigurationFilter ruf{true, true, true};
  const auto q0 = kin.nearest({down, p}, workcell::robot::Joints::Zero(), ruf);
  const auto q1 = kin.nearest({down, p + 1e-3 * v}, q0->q, ruf);
  ASSERT_TRUE(q0 && q1);
  const workcell::robot::Joints qd = (q1->q - q0->q) / 1e-3;
  // A velocity limit just under |q̇1| is exceeded, one just over it is not.
  auto tight = model;
  (*tight.max_velocity)[0] = 0.99 * std::abs(qd[0]);
  const auto excess = JointLimitCheck(tight, {true, true, true}).check(p, v, Vec3::Zero());
  ASSERT_TRUE(excess);
  EXPECT_EQ(excess->joint, 0);
  EXPECT_NEAR(excess->value, qd[0], 1e-3 * std::abs(qd[0]));
  (*tight.max_velocity)[0] = 1.01 * std::abs(qd[0]);
  const auto within = JointLimitCheck(tight, {true, true, true}).check(p, v, Vec3::Zero());
  EXPECT_TRUE(!within || within->joint != 0);
}

// The thesis cell's return: from the end of synchronisation, moving with the belt at 100 mm/s, to
// home.
const Vec3 kSyncEnd(0.45, 0.50, -0.20), kBeltVelocity(0.1, 0, 0), kHome(0.21, 0.42, -0.05);
constexpr double kSample = 0.0288;

FittedMove fit_return(const workcell::robot::RobotModel& model, const MoveLimits& limits) {
  const JointLimitCheck check(model, {true, true, true});
  return fit_to_joint_limits(limits, kSample, kSyncEnd, kBeltVelocity, kHome, check);
}

// Whether the move at `limits`, stepped sample by sample, keeps the check: an independent walk.
bool keeps_limits(const workcell::robot::RobotModel& model, const MoveLimits& limits) {
  const JointLimitCheck check(model, {true, true, true});
  PointToPoint move(limits, kSample);
  move.start(kBeltVelocity);
  Vec3 command = kSyncEnd, before = kBeltVelocity;
  while (!move.arrived()) {
    const Vec3 step = move.step(command, kHome);
    command += step;
    const Vec3 v = move.arrived() ? Vec3::Zero() : Vec3(step / kSample);
    if (check.check(command, v, (v - before) / kSample)) return false;
    before = v;
  }
  return true;
}

TEST(ReturnFit, TheThesisReturnKeepsThePumasLimitsAtFullSpeed) {
  const auto fit = fit_return(puma(), MoveLimits{0.2, 1.0});
  EXPECT_FALSE(fit.at_full_scale);
  EXPECT_EQ(fit.scale, 1.0);
  EXPECT_EQ(fit.limits.speed, 0.2);
  EXPECT_EQ(describe(fit), "");
}

TEST(ReturnFit, AReturnTooFastForAJointIsSlowedToTheFastestThatKeepsItsLimits) {
  // 1 m/s and 20 m/s²: the first sample's acceleration asks joint 2 for more than its torque.
  const MoveLimits fast{1.0, 20.0};
  const auto fit = fit_return(puma(), fast);
  ASSERT_TRUE(fit.at_full_scale);
  EXPECT_EQ(fit.at_full_scale->kind, JointLimitExcess::Kind::torque);
  EXPECT_EQ(fit.at_full_scale->joint, 1);
  EXPECT_GT(std::abs(fit.at_full_scale->value), fit.at_full_scale->limit);
  EXPECT_TRUE(fit.feasible);
  EXPECT_GT(fit.scale, FittedMove::kSlowestScale);
  EXPECT_LT(fit.scale, 1.0);
  EXPECT_DOUBLE_EQ(fit.limits.speed, fast.speed * fit.scale);
  EXPECT_DOUBLE_EQ(fit.limits.acceleration, fast.acceleration * fit.scale * fit.scale);
  // The fit keeps the limits, and a scale 2 % faster would not: the largest, to the bisection's 1 %.
  EXPECT_TRUE(keeps_limits(puma(), fit.limits));
  const double faster = fit.scale + 0.02;
  EXPECT_FALSE(keeps_limits(puma(), MoveLimits{fast.speed * faster, fast.acceleration * faster * faster}));
  const std::string text = describe(fit);
  EXPECT_NE(text.find("the return ran at"), std::string::npos) << text;
  EXPECT_NE(text.find("joint 2 at"), std::string::npos) << text;
  EXPECT_NE(text.find("over its torque limit"), std::string::npos) << text;
}

TEST(ReturnFit, AReturnOverALimitEvenAtItsSlowestIsSaidToBeInfeasible) {
  // Joint 2 holds the arm up against gravity with tens of N·m: 20 N·m is not enough at any speed.
  auto model = puma();
  auto& drive = (*model.drives)[1];
  drive.max_torque = 20.0 / std::abs(drive.gear_ratio);
  const auto fit = fit_return(model, MoveLimits{0.2, 1.0});
  ASSERT_TRUE(fit.at_full_scale);
  EXPECT_FALSE(fit.feasible);
  EXPECT_EQ(fit.scale, FittedMove::kSlowestScale);
  EXPECT_NE(describe(fit).find("even at 5 % of its speed"), std::string::npos) << describe(fit);
}

}  // namespace
