#include "workcell/planning/reduced_torque.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "workcell/planning/minimum_time.hpp"

namespace workcell::planning {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

double horizontal_axis(const EllipseProblem& p, double x_vo) { return std::hypot(x_vo, p.y_mo); }

double remaining_arc(const EllipseProblem& p, double x_vo) {
  return ellipse_arc(horizontal_axis(p, x_vo), std::abs(p.z_mo), p.beta);
}

}  // namespace

double virtual_interception_residual(const EllipseProblem& p, double x_vo) {
  return p.belt_speed * remaining_arc(p, x_vo) - p.robot_speed * (x_vo - p.c1);
}

EllipseSolution solve_virtual_interception_exact(const EllipseProblem& p) {
  // The meeting is not earlier than now: x_vo ≥ C1, where the residual is v_c·S ≥ 0. Step
  // downstream with growing steps to the first sign change (the earliest meeting), then bisect
  // with secant steps (Illinois) to machine precision.
  auto f = [&](double x) { return virtual_interception_residual(p, x); };
  double lo = p.c1, f_lo = f(lo);
  if (f_lo == 0.0) return {lo, {}};
  double hi = lo, f_hi = f_lo;
  // The arc grows no faster than the ellipse's horizontal axis, which grows no faster than x_vo, so
  // df/dx ≤ v_c − V_r: when the robot is the faster, f falls at least that fast, its one root lies
  // at most f(C1)/(V_r − v_c) downstream, and that point brackets it at once.
  if (const double margin = p.robot_speed - p.belt_speed; margin > 0.0 && f_lo > 0.0) {
    const double bound = lo + f_lo / margin;
    if (const double f_bound = f(bound); f_bound <= 0.0) {
      hi = bound;
      f_hi = f_bound;
    }
  }
  double step = std::max(0.01, 0.05 * (std::abs(p.c1) + remaining_arc(p, p.c1)));
  for (int i = 0; i < 60 && f_hi > 0.0; ++i) {
    lo = hi;
    f_lo = f_hi;
    hi = lo + step;
    f_hi = f(hi);
    step *= 1.5;
    if (hi - p.c1 > 1e3) break;
  }
  if (f_hi > 0.0)
    return {std::nullopt, Refusal{Refusal::Code::no_elliptical_interception, {p.robot_speed, p.belt_speed}}};
  int side = 0;
  for (int i = 0; i < 200; ++i) {
    const double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double fx = f(x);
    if (fx == 0.0 || hi - lo <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x))) return {x, {}};
    if ((fx > 0.0) == (f_lo > 0.0)) {
      lo = x;
      f_lo = fx;
      if (side == -1) f_hi /= 2;
      side = -1;
    } else {
      hi = x;
      f_hi = fx;
      if (side == 1) f_lo /= 2;
      side = 1;
    }
  }
  return {0.5 * (lo + hi), {}};
}

EllipseSolution solve_virtual_interception_linearised(const EllipseProblem& p, const LinearisedEllipticE& e) {
  if (p.belt_speed <= 0.0) return {p.c1, {}};
  const double ratio = p.robot_speed / p.belt_speed;  // V_r / v_c
  const double y2 = p.y_mo * p.y_mo, z2 = p.z_mo * p.z_mo;
  // (4.32) with E(α, β) ≈ m·α + c and the design conditions of (4.33)–(4.35), √(x² + y² − z²) ≈ |x|
  // and √(x² + y²) ≈ |x| + y²/(2|x|), is the quadratic (m + c − σR)·w² + R·C1·w + c·y²/2 = 0 in
  // w = |x_vo|, σ = sign x_vo (4.36; the thesis writes σ = +1 and + V_r in CC, erratum 4). Every
  // positive root of every segment is a candidate; the least residual of (4.32) wins (step 5,
  // with x_vo − C1 as in (4.29)).
  // Chasing the part (σ = +1), the w² coefficient is E(α ≈ 1) − V_r/v_c ≈ 1 − V_r/v_c: once that is
  // within the linearised E's error (a few %), its sign and the root are the fit's, not the cell's.
  constexpr double kNearlyEqual = 0.05;
  const bool nearly_equal = std::abs(ratio - 1.0) <= kNearlyEqual;
  const Refusal degenerate{Refusal::Code::speeds_nearly_equal, {p.robot_speed, p.belt_speed, std::abs(ratio - 1.0)}};
  std::optional<double> best;
  bool best_chases = false;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int seg = 0; seg < e.segments(); ++seg) {
    const auto line = e.line(seg, p.beta);
    for (double sigma : {1.0, -1.0}) {
      const double qa = line.slope + line.intercept - sigma * ratio, qb = ratio * p.c1, qc = line.intercept * y2 / 2;
      const double disc = qb * qb - 4 * qa * qc;
      if (qa == 0.0 || disc < 0.0) continue;
      for (double root_sign : {1.0, -1.0}) {
        const double w = (-qb + root_sign * std::sqrt(disc)) / (2 * qa);
        const double x = sigma * w;
        if (!(w > 0.0) || x < p.c1) continue;
        const double a2 = x * x + y2;
        if (a2 <= z2) continue;  // α would be imaginary: the thesis's form needs a > b
        const double alpha = std::sqrt((a2 - z2) / a2);
        const double residual = std::sqrt(a2) * e.value(alpha, p.beta) - ratio * (x - p.c1);
        if (std::abs(residual) < best_residual) {
          best_residual = std::abs(residual);
          best = x;
          best_chases = sigma > 0.0;
        }
      }
    }
  }
  if (nearly_equal && (!best || best_chases)) return {std::nullopt, degenerate};
  if (!best) return {std::nullopt, Refusal{Refusal::Code::no_linearised_root, {}}};
  return {best, {}};
}

ReducedTorqueModel::ReducedTorqueModel(const ReducedTorqueConfig& config)
    : config_(config), linearised_(std::make_shared<LinearisedEllipticE>(config.segments)) {}

void ReducedTorqueModel::reset() {
  stage_ = Stage::intercept;
  start_.reset();
  beta_ = kHalfPi;
  velocity_x_ = 0.0;
  first_.reset();
  last_samples_.reset();
}

EllipseProblem ReducedTorqueModel::problem(const PathInput& in) const {
  const Vec3& a = *start_;
  return {in.part.x() + in.belt_speed * config_.timing.preparatory_delay + config_.lead - a.x(),
          in.part.y() - a.y(),
          in.part.z() - a.z(),
          beta_,
          in.belt_speed,
          config_.robot_speed};
}

// A robot faster than the belt meets it once (solve_virtual_interception_exact), at or before
// sample n exactly when (4.29)'s residual at the part's position then, C1 + v_c·n·τs, is ≤ 0. So
// N = ⌈T/τs⌉ follows from a residual or two beside the last sample's N (one less, as a rule),
// where the root itself to machine precision takes a dozen: the same N, for a sixth of the work.
std::optional<double> ReducedTorqueModel::samples_from_last(const EllipseProblem& p) const {
  if (!last_samples_ || !(p.belt_speed > 0.0) || !(p.robot_speed > p.belt_speed)) return std::nullopt;
  const double period = config_.timing.sample_period;
  // The 1e-9 of a sample is the slack of ⌈T/τs − 1e-9⌉ below.
  const auto met_by = [&](double n) {
    return virtual_interception_residual(p, p.c1 + p.belt_speed * (n + 1e-9) * period) <= 0.0;
  };
  double n = std::max(1.0, *last_samples_ - 1.0);
  if (met_by(n)) {
    while (n > 1.0 && met_by(n - 1.0)) n -= 1.0;
    return n;
  }
  // Later than expected (the belt sped up): a few samples on, or the full solution.
  for (int tries = 0; tries < 8; ++tries)
    if (met_by(n += 1.0)) return n;
  return std::nullopt;
}

PathStep ReducedTorqueModel::intercept(const PathInput& in) {
  PathStep out;
  out.phase = Phase::intercept;
  if (!start_) start_ = in.command;
  const auto p = problem(in);
  const bool exact_solver = config_.solver == EllipseSolver::exact;
  const auto& timing = config_.timing;
  // The solver gives the meeting at speed V_r; the robot can only arrive at a sample instant. Aim at
  // the meeting N whole samples from now (N = ⌈T/τs⌉) and cover the arc in N equal steps, at most
  // V_r·τs each, so the part is exactly s behind B′ when the effector gets there (4.55 then holds).
  std::optional<double> samples_known = exact_solver && first_ ? samples_from_last(p) : std::nullopt;
  std::optional<double> x_solved;
  if (!samples_known) {
    const auto sol =
        exact_solver ? solve_virtual_interception_exact(p) : solve_virtual_interception_linearised(p, *linearised_);
    if (!first_) {
      // Both solvers once, at the first sample, for the summary; then only the chosen one runs.
      const auto exact = exact_solver ? sol : solve_virtual_interception_exact(p);
      const auto lin = exact_solver ? solve_virtual_interception_linearised(p, *linearised_) : sol;
      if (exact.x_vo)
        first_ = SolverComparison{*exact.x_vo, lin.x_vo.value_or(std::numeric_limits<double>::quiet_NaN())};
    }
    if (!sol.x_vo) {
      out.refusal = sol.refusal;
      return out;
    }
    x_solved = sol.x_vo;
  }
  const double step_max = config_.robot_speed * timing.sample_period;
  const double samples = samples_known ? *samples_known : [&] {
    const double t_meet =
        p.belt_speed > 0.0 ? (*x_solved - p.c1) / p.belt_speed : remaining_arc(p, *x_solved) / config_.robot_speed;
    return std::max(1.0, std::ceil(t_meet / timing.sample_period - 1e-9));
  }();
  last_samples_ = samples;
  const double x_vo = p.belt_speed > 0.0 ? p.c1 + p.belt_speed * samples * timing.sample_period : *x_solved;
  const double a = horizontal_axis(p, x_vo), b = std::abs(p.z_mo);
  const EllipseArc ellipse(a, b);
  const double arc = ellipse.at(beta_);
  const double step = std::min(step_max, arc / samples);
  out.predicted_intercept_time = samples * timing.sample_period;

  // The ellipse: centre I below (or above) A at B′'s height, horizontal axis toward B′.
  const Vec3& start = *start_;
  const Vec3 centre(start.x(), start.y(), start.z() + p.z_mo);
  const Vec3 horizontal = a > 0.0 ? Vec3(x_vo / a, p.y_mo / a, 0.0) : Vec3(1.0, 0.0, 0.0);
  const Vec3 vertical(0.0, 0.0, p.z_mo < 0.0 ? 1.0 : -1.0);
  auto point = [&](double beta) { return centre + a * std::cos(beta) * horizontal + b * std::sin(beta) * vertical; };

  if (arc <= step * (1 + 1e-12)) {
    // Last step: land on B′ (x velocity zero there) and start the transition.
    out.increment = point(0.0) - in.command;
    out.interception_completed = true;
    stage_ = Stage::transition;
    velocity_x_ = 0.0;
    return out;
  }
  // Advance exactly `step` along the arc (the exact form of 4.50's Δβ), from 4.50's own first-order
  // Δβ = step / (dS/dβ).
  const double rate = ellipse_arc_rate(a, b, beta_);
  beta_ = ellipse.angle_for(arc - step, rate > 0.0 ? beta_ - step / rate : beta_);
  out.increment = point(beta_) - in.command;
  return out;
}

PathStep ReducedTorqueModel::transition(const PathInput& in) {
  const auto& t = config_.timing;
  // Gap between the command and where the part's target was one sample ago (the command
  // leads the part by τa in synchronisation). A constant acceleration (v_c − v)²/(2·gap) brings
  // both gap and relative speed to zero together: (4.56) with the measured gap instead of s, so
  // an inexact B′ still ends in synchronisation.
  const double target = in.part.x() + in.belt_speed * t.total_delay;
  const double gap = in.command.x() - (target - in.belt_speed * t.sample_period);
  const double closing = in.belt_speed - velocity_x_;
  if (gap > 1e-9 && closing > 1e-9) {
    const double accel = closing * closing / (2 * gap);
    const double v_next = velocity_x_ + accel * t.sample_period;
    if (v_next < in.belt_speed) {
      PathStep out;
      out.phase = Phase::transition;
      out.increment = Vec3(0.5 * (velocity_x_ + v_next) * t.sample_period, in.part.y() - in.command.y(),
                           in.part.z() - in.command.z());
      velocity_x_ = v_next;
      return out;
    }
  }
  stage_ = Stage::synchronise;
  return {MinimumTimeModel::synchronise(in, t), Phase::synchronise, false, std::nullopt, 0.0};
}

PathStep ReducedTorqueModel::step(const PathInput& in) {
  switch (stage_) {
    case Stage::intercept: return intercept(in);
    case Stage::transition: return transition(in);
    case Stage::synchronise: break;
  }
  return {MinimumTimeModel::synchronise(in, config_.timing), Phase::synchronise, false, std::nullopt, 0.0};
}

std::vector<std::pair<std::string, double>> ReducedTorqueModel::parameters() const {
  std::vector<std::pair<std::string, double>> p = {
      {"robot_speed_mm_s", config_.robot_speed * 1e3},
      {"lead_s_mm", config_.lead * 1e3},
      {"linearised_segments", static_cast<double>(linearised_->segments())},
      {"sample_period_ms", config_.timing.sample_period * 1e3},
      {"preparatory_delay_ms", config_.timing.preparatory_delay * 1e3},
      {"total_delay_ms", config_.timing.total_delay * 1e3}};
  if (first_) {
    p.emplace_back("x_vo_exact_mm", first_->exact_x_vo * 1e3);
    p.emplace_back("x_vo_linearised_mm", first_->linearised_x_vo * 1e3);
    p.emplace_back("x_vo_difference_mm", (first_->linearised_x_vo - first_->exact_x_vo) * 1e3);
  }
  return p;
}

}  // namespace workcell::planning
