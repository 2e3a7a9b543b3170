// Cost of one path step, minimum-time, reduced-torque (each solver of the virtual interception
// point) and jerk-limited (one re-planning of all three axes), and of the RT solvers alone, beside the thesis's
// transputer: "the slave transputer solves the linearised elliptical integral in 1.11 msec, compared to 8.5 msec for
// the IBM-AT" (3.5.6).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "workcell/planning/jerk_limited.hpp"
#include "workcell/planning/joint_limits.hpp"
#include "workcell/planning/minimum_time.hpp"
#include "workcell/planning/point_to_point.hpp"
#include "workcell/planning/reduced_torque.hpp"
#include "workcell/robot/model.hpp"

namespace {

using namespace workcell::planning;
using workcell::Vec3;

constexpr double t800 = 1.11e-3, ibm_at = 8.5e-3;  // s per linearised solve (3.5.6)
const ControllerTiming thesis_timing{0.0288, 0.0673, 0.0961};
constexpr double belt_speed = 0.1, robot_speed = 0.2, lead = 0.01;

// The thesis cell when the observation arrives: home (210, 420, −50) mm, the part's target
// (x, 500, −200) mm on the belt at 100 mm/s.
PathInput thesis_start() {
  PathInput in;
  in.command = workcell::Vec3(0.21, 0.42, -0.05);
  in.part = workcell::Vec3(-0.70, 0.50, -0.20);
  in.belt_speed = belt_speed;
  return in;
}

// The thesis's times, printed beside this machine's.
void thesis_counters(benchmark::State& state) {
  state.counters["thesis_T800_ms"] = t800 * 1e3;
  state.counters["thesis_IBM_AT_ms"] = ibm_at * 1e3;
}

// One step per iteration along a whole interception, as the path task runs it every τs: the
// command follows the increments, the part moves v_c·τs; a new interception starts when one ends.
void replay_interception(benchmark::State& state, PathModel& model) {
  const PathInput start = thesis_start();
  PathInput in = start;
  double interceptions = 0;
  for (auto _ : state) {
    const PathStep st = model.step(in);
    benchmark::DoNotOptimize(st.increment);
    in.command += st.increment;
    in.part.x() += belt_speed * thesis_timing.sample_period;
    ++in.k;
    if (st.interception_completed || st.phase != Phase::intercept || st.refusal) {
      model.reset();
      in = start;
      ++interceptions;
    }
  }
  state.counters["samples_per_interception"] = static_cast<double>(state.iterations()) / std::max(1.0, interceptions);
  thesis_counters(state);
}

void BM_MinimumTimeStep(benchmark::State& state) {
  MinimumTimeModel mt({robot_speed, thesis_timing});
  replay_interception(state, mt);
}
BENCHMARK(BM_MinimumTimeStep);

// One re-planning per iteration (docs/jerk_limited.md): 1000 mm/s², 10000 mm/s³ on each axis.
void BM_JerkLimitedStep(benchmark::State& state) {
  JerkLimitedModel jl({robot_speed, 1.0, 10.0, thesis_timing});
  replay_interception(state, jl);
}
BENCHMARK(BM_JerkLimitedStep);

// Fitting the thesis cell's return (synchronisation's end to home, leaving at the belt's 100 mm/s)
// to the PUMA's joint limits, once per return: argument 0 the scenario's 200 mm/s and 1 m/s²,
// which keep them (one walk of the move); 1 at 1000 mm/s and 20 m/s², slowed to 66 % by bisection.
void BM_ReturnFit(benchmark::State& state) {
  auto model = workcell::robot::load_robot(workcell::robot::resolve_robot("puma560"));
  model.tool.position = Vec3(0, 0, 0.15625);
  const JointLimitCheck check(model, {true, true, true});
  const MoveLimits limits = state.range(0) == 0 ? MoveLimits{0.2, 1.0} : MoveLimits{1.0, 20.0};
  FittedMove fit;
  for (auto _ : state) {
    fit = fit_to_joint_limits(limits, thesis_timing.sample_period, Vec3(0.45, 0.50, -0.20), Vec3(0.1, 0, 0),
                              Vec3(0.21, 0.42, -0.05), check);
    benchmark::DoNotOptimize(fit);
  }
  state.counters["scale"] = fit.scale;
}
BENCHMARK(BM_ReturnFit)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ReducedTorqueStepExact(benchmark::State& state) {
  ReducedTorqueModel rt({robot_speed, lead, EllipseSolver::exact, 3, thesis_timing});
  replay_interception(state, rt);
}
BENCHMARK(BM_ReducedTorqueStepExact);

// Argument: the number of segments n_s.
void BM_ReducedTorqueStepLinearised(benchmark::State& state) {
  ReducedTorqueModel rt(
      {robot_speed, lead, EllipseSolver::linearised, static_cast<int>(state.range(0)), thesis_timing});
  replay_interception(state, rt);
}
BENCHMARK(BM_ReducedTorqueStepLinearised)->DenseRange(1, 4);

// The solvers alone, on the first sample's problem (4.29).
EllipseProblem first_problem() {
  const PathInput in = thesis_start();
  return {in.part.x() + belt_speed * thesis_timing.preparatory_delay + lead - in.command.x(),
          in.part.y() - in.command.y(),
          in.part.z() - in.command.z(),
          std::numbers::pi / 2,
          belt_speed,
          robot_speed};
}

void BM_SolveExact(benchmark::State& state) {
  EllipseProblem p = first_problem();
  for (auto _ : state) {
    benchmark::DoNotOptimize(solve_virtual_interception_exact(p));
    p.c1 += 1e-12;  // a new problem each time
  }
  thesis_counters(state);
}
BENCHMARK(BM_SolveExact);

void BM_SolveLinearised(benchmark::State& state) {
  EllipseProblem p = first_problem();
  const LinearisedEllipticE e(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(solve_virtual_interception_linearised(p, e));
    p.c1 += 1e-12;
  }
  thesis_counters(state);
}
BENCHMARK(BM_SolveLinearised)->DenseRange(1, 4);

// E(φ | k), as the path model evaluates it, in Carlson's form (planning::legendre_e) and by the
// peer in the same process, libstdc++'s std::ellint_2.
template <class E>
void elliptic_e(benchmark::State& state, E e) {
  double k = 0.3, phi = 0.2;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e(k, phi));
    k = k > 0.95 ? 0.3 : k + 1e-3;  // across the range the path uses
    phi = phi > 1.5 ? 0.2 : phi + 1e-3;
  }
}
void BM_LegendreE_Ours(benchmark::State& state) {
  elliptic_e(state, [](double k, double phi) { return legendre_e(k, phi); });
}
BENCHMARK(BM_LegendreE_Ours);
void BM_LegendreE_StdEllint2(benchmark::State& state) {
  elliptic_e(state, [](double k, double phi) { return std::ellint_2(k, phi); });
}
BENCHMARK(BM_LegendreE_StdEllint2);

}  // namespace

BENCHMARK_MAIN();
