#include "workcell/planning/reduced_torque.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace workcell::planning;

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

// Composite Simpson on √(a² sin² t + b² cos² t): an independent check of the arc length.
double arc_by_quadrature(double a, double b, double beta) {
  const int n = 2000;
  const double h = beta / n;
  auto f = [&](double t) { return std::sqrt(a * a * std::sin(t) * std::sin(t) + b * b * std::cos(t) * std::cos(t)); };
  double s = f(0) + f(beta);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(i * h);
  return s * h / 3;
}

TEST(Ellipse, ArcLengthMatchesQuadrature) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> len(0.0, 1.0), ang(0.0, kHalfPi);
  for (int i = 0; i < 300; ++i) {
    const double a = len(rng), b = len(rng), beta = ang(rng);  // a < b included
    EXPECT_NEAR(ellipse_arc(a, b, beta), arc_by_quadrature(a, b, beta), 1e-11) << a << " " << b << " " << beta;
  }
  // Degenerate ellipses: a segment (b = 0) and a quarter circle.
  EXPECT_NEAR(ellipse_arc(0.5, 0.0, kHalfPi), 0.5, 1e-15);
  EXPECT_NEAR(ellipse_arc(0.3, 0.3, kHalfPi), 0.3 * kHalfPi, 1e-15);
}

TEST(Ellipse, AngleForArcInvertsTheArc) {
  for (double a : {0.05, 0.4, 0.9})
    for (double b : {0.0, 0.15, 0.6})
      for (double f : {0.0, 0.01, 0.3, 0.77, 1.0}) {
        const double total = ellipse_arc(a, b, kHalfPi), s = f * total;
        EXPECT_NEAR(ellipse_arc(a, b, ellipse_angle_for_arc(a, b, s)), s, 1e-12);
      }
}

TEST(Ellipse, LinearisationErrorLikeTable41) {
  // Table 4.1 (φ = 90°): one segment 7.7–12.1 %, and three or four segments within 2 %.
  for (int n = 1; n <= 4; ++n) {
    const LinearisedEllipticE e(n);
    const auto err = e.rms_relative_error(kHalfPi);
    ASSERT_EQ(err.size(), static_cast<std::size_t>(n));
    double worst = 0;
    for (double x : err) worst = std::max(worst, x);
    if (n == 1) {
      EXPECT_GT(worst, 0.02);
    }
    if (n >= 3) {
      EXPECT_LT(worst, 0.02);
    }
    if (n > 1) {
      EXPECT_LT(worst, LinearisedEllipticE(n - 1).rms_relative_error(kHalfPi)[0] + 0.05);
    }
  }
  // More segments, smaller worst error.
  auto worst = [](int n) {
    double w = 0;
    for (double x : LinearisedEllipticE(n).rms_relative_error(kHalfPi)) w = std::max(w, x);
    return w;
  };
  EXPECT_LT(worst(8), worst(4));
  EXPECT_LT(worst(4), worst(1));
}

EllipseProblem thesis_like(double c1, double y, double z, double beta, double vc = 0.1, double vr = 0.2) {
  return {c1, y, z, beta, vc, vr};
}

TEST(VirtualInterception, ExactSolverSatisfies429) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double vc = 0.02 + 0.25 * u(rng);
    const auto p = thesis_like(-1.2 * u(rng) - 0.05, 0.3 * (u(rng) - 0.5), -0.4 * u(rng), kHalfPi * u(rng), vc,
                               vc * (1.05 + 3 * u(rng)));
    const auto sol = solve_virtual_interception_exact(p);
    ASSERT_TRUE(sol.x_vo) << describe(*sol.refusal);
    // (4.29): a·E(α, φ) = (V_r/v_c)(x_vo − C1), to 1e-9 relative.
    const double rhs = p.robot_speed / p.belt_speed * (*sol.x_vo - p.c1);
    const double a = std::hypot(*sol.x_vo, p.y_mo);
    const double lhs = ellipse_arc(a, std::abs(p.z_mo), p.beta);
    EXPECT_NEAR(lhs, rhs, 1e-9 * std::max(rhs, 1e-3));
    EXPECT_GE(*sol.x_vo, p.c1);
  }
}

TEST(VirtualInterception, StoppedBeltMeetsThePartWhereItIs) {
  const auto sol = solve_virtual_interception_exact(thesis_like(-0.5, 0.08, -0.15, kHalfPi, 0.0, 0.2));
  ASSERT_TRUE(sol.x_vo);
  EXPECT_DOUBLE_EQ(*sol.x_vo, -0.5);
}

TEST(VirtualInterception, NoSolutionForASlowRobot) {
  // A robot slower than the belt chasing a part that is already downstream.
  const auto sol = solve_virtual_interception_exact(thesis_like(0.2, 0.1, -0.2, kHalfPi, 0.2, 0.1));
  EXPECT_FALSE(sol.x_vo);
  ASSERT_TRUE(sol.refusal);
  EXPECT_EQ(sol.refusal->code, Refusal::Code::no_elliptical_interception);
  EXPECT_NE(describe(*sol.refusal).find("4.29"), std::string::npos);
}

TEST(VirtualInterception, ARobotBarelyFasterThanTheBeltIsRefusedForWhatItIs) {
  // Chasing a part 50 mm downstream with V_r 2 % above v_c: the meeting exists (2.5 m on), but the
  // linearised quadratic's w² coefficient, 1 − V_r/v_c, is within its fit's error of zero. The
  // refusal says so and names the way out, not a downstream limit the fit's root happens to pass.
  const auto p = thesis_like(0.05, 0.08, -0.15, kHalfPi, 0.196, 0.2);
  ASSERT_TRUE(solve_virtual_interception_exact(p).x_vo);
  const auto sol = solve_virtual_interception_linearised(p, LinearisedEllipticE(3));
  EXPECT_FALSE(sol.x_vo);
  ASSERT_TRUE(sol.refusal);
  EXPECT_EQ(sol.refusal->code, Refusal::Code::speeds_nearly_equal);
  const auto text = describe(*sol.refusal);
  EXPECT_NE(text.find("V_r = 200.0 mm/s is within 2.0 % of the belt's speed v_c = 196.0 mm/s"), std::string::npos)
      << text;
  EXPECT_NE(text.find("exact solver"), std::string::npos) << text;
  // Far from V_r = v_c the same chase is solved, and head-on (the part upstream) even at 2 %.
  EXPECT_TRUE(
      solve_virtual_interception_linearised(thesis_like(0.05, 0.08, -0.15, kHalfPi, 0.1, 0.2), LinearisedEllipticE(3))
          .x_vo);
  EXPECT_TRUE(
      solve_virtual_interception_linearised(thesis_like(-0.9, 0.08, -0.15, kHalfPi, 0.196, 0.2), LinearisedEllipticE(3))
          .x_vo);
}

TEST(VirtualInterception, LinearisedSolverErrorShrinksWithSegments) {
  // Under the thesis's design conditions (y_mo ≈ z_mo, small y_mo/x_vo) what is left is the
  // linearisation of E: its error in x_vo falls with the number of segments, and with three or
  // more segments it is within the ~2 % of Table 4.1 applied to the arc.
  const auto p = thesis_like(-0.9, 0.12, -0.12, kHalfPi);
  const double exact = *solve_virtual_interception_exact(p).x_vo;
  const double arc = ellipse_arc(std::hypot(exact, p.y_mo), 0.12, kHalfPi);
  auto error = [&](int n) {
    const auto lin = solve_virtual_interception_linearised(p, LinearisedEllipticE(n));
    EXPECT_TRUE(lin.x_vo) << n;
    return std::abs(lin.x_vo.value_or(1e9) - exact);
  };
  for (int n : {3, 4, 8}) {
    EXPECT_LT(error(n), 0.02 * arc) << n;
    EXPECT_LT(error(n), error(1)) << n;
  }
}

ControllerTiming thesis_timing() { return {0.0288, 0.0673, 0.0961}; }

TEST(ReducedTorque, ArrivesAtBPrimeWithoutXVelocityThenSynchronises) {
  // Kinematic replay of the model on a part at constant speed, the robot's command as its state.
  for (double lead : {0.0, 0.01, 0.05}) {
    ReducedTorqueModel rt({0.2, lead, EllipseSolver::exact, 3, thesis_timing()});
    PathInput in;
    in.command = workcell::Vec3(0.21, 0.3, -0.1);
    in.part = workcell::Vec3(-0.72, 0.38, -0.25);
    in.belt_speed = 0.1;
    int k = 0, landed_at = -1, synced_at = -1;
    workcell::Vec3 last_intercept_increment = workcell::Vec3::Zero(), before_last = workcell::Vec3::Zero();
    workcell::Vec3 b_prime = workcell::Vec3::Zero();
    double part_at_landing = 0;
    for (; k < 2000 && synced_at < 0; ++k) {
      in.k = k;
      const auto st = rt.step(in);
      ASSERT_FALSE(st.refusal);
      EXPECT_LE(st.increment.norm(), 0.2 * 0.0288 * (1 + 1e-9)) << k;  // continuous, never faster than V_r
      if (st.phase == Phase::intercept) {
        before_last = last_intercept_increment;
        last_intercept_increment = st.increment;
      }
      in.command += st.increment;
      if (st.interception_completed) {
        landed_at = k;
        b_prime = in.command;
        part_at_landing = in.part.x() + 0.1 * 0.0961;  // where the part is when the effector gets there
      }
      if (st.phase == Phase::synchronise) synced_at = k;
      in.part.x() += 0.1 * 0.0288;
    }
    ASSERT_GE(landed_at, 0);
    ASSERT_GT(synced_at, landed_at);
    // B′ is s ahead of the part, reached moving vertically (no x velocity).
    EXPECT_NEAR(b_prime.x() - part_at_landing, lead, 1e-9) << lead;
    EXPECT_NEAR(b_prime.z(), -0.25, 1e-12);
    // x velocity ∝ sin β vanishes linearly at B′: the x part of the last two steps goes as 3 : 1.
    EXPECT_LT(std::abs(last_intercept_increment.x()), 0.1 * 0.2 * 0.0288) << lead;
    EXPECT_NEAR(last_intercept_increment.x() / before_last.x(), 1.0 / 3.0, 0.05) << lead;
    // (4.55): the transition lasts 2s/v_c, to within a sample.
    EXPECT_NEAR((synced_at - landed_at - 1) * 0.0288, 2 * lead / 0.1, 0.0288 + 1e-9) << lead;
  }
}

TEST(ReducedTorque, EverySamplesMeetingCountIsTheFullSolutions) {
  // After the first sample the model counts the samples to the meeting from the last count
  // (samples_from_last); at every sample it must be ⌈T/τs⌉ of the root solved in full, also while
  // the belt speeds up and slows down.
  const auto timing = thesis_timing();
  const double lead = 0.01;
  ReducedTorqueModel rt({0.2, lead, EllipseSolver::exact, 3, timing});
  PathInput in;
  in.command = workcell::Vec3(0.21, 0.3, -0.1);
  in.part = workcell::Vec3(-0.72, 0.38, -0.25);
  const workcell::Vec3 start = in.command;
  double beta = kHalfPi;
  int compared = 0;
  for (int k = 0; k < 400; ++k) {
    in.k = k;
    in.belt_speed = 0.1 * (1.0 + 0.3 * std::sin(0.2 * k));
    // The problem the model solves at this sample (ReducedTorqueModel::problem).
    const EllipseProblem p{in.part.x() + in.belt_speed * timing.preparatory_delay + lead - start.x(),
                           in.part.y() - start.y(),
                           in.part.z() - start.z(),
                           beta,
                           in.belt_speed,
                           0.2};
    const auto st = rt.step(in);
    ASSERT_FALSE(st.refusal) << k;
    if (st.phase != Phase::intercept) break;
    const auto full = solve_virtual_interception_exact(p);
    ASSERT_TRUE(full.x_vo) << k;
    const double t_meet = (*full.x_vo - p.c1) / p.belt_speed;
    const double samples = std::max(1.0, std::ceil(t_meet / timing.sample_period - 1e-9));
    EXPECT_DOUBLE_EQ(st.predicted_intercept_time, samples * timing.sample_period) << k;
    ++compared;
    if (st.interception_completed) break;
    // β of the new command on this sample's ellipse, for the next sample's problem.
    const double x_vo = p.c1 + p.belt_speed * samples * timing.sample_period;
    const double a = std::hypot(x_vo, p.y_mo);
    in.command += st.increment;
    const workcell::Vec3 centre(start.x(), start.y(), start.z() + p.z_mo);
    const workcell::Vec3 d = in.command - centre;
    beta = std::atan2(d.z() * (p.z_mo < 0 ? 1.0 : -1.0) / std::abs(p.z_mo), std::hypot(d.x(), d.y()) / a);
    in.part.x() += in.belt_speed * timing.sample_period;
  }
  EXPECT_GT(compared, 50);
}

}  // namespace
