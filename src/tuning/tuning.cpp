#include "workcell/tuning/tuning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "workcell/config/reader.hpp"

namespace workcell::tuning {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double rms(const std::vector<double>& v, double mean) {
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// The oscillation's period from the autocorrelation of the mean-free error: the lag of its first
// peak after it has gone negative (0 when it never does: no oscillation). Robust to the counters'
// quantisation noise, which crossings of the mean are not.
double oscillation_period(const std::vector<double>& e, double mean, double sample_period) {
  const std::size_t n = e.size();
  auto acf = [&](std::size_t lag) {
    double s = 0;
    for (std::size_t i = 0; i + lag < n; ++i) s += (e[i] - mean) * (e[i + lag] - mean);
    return s / static_cast<double>(n - lag);
  };
  std::size_t lag = 1;
  while (lag < n / 2 && acf(lag) > 0.0) ++lag;
  if (lag >= n / 2) return 0.0;
  std::size_t best = lag;
  double best_value = acf(lag);
  for (; lag < n / 2; ++lag) {
    const double a = acf(lag);
    if (a > best_value) {
      best_value = a;
      best = lag;
    } else if (best_value > 0.0 && a < best_value) {
      break;  // past the first peak
    }
  }
  return best_value > 0.0 ? static_cast<double>(best) * sample_period : 0.0;
}

// A trial's run must have synchronised: without it there is no loop to watch, whatever the gains.
Trial trial(const sim::Scenario& base, const feedback::PidGains& gains) {
  const auto run = sim::simulate(with_gains(base, gains));
  if (!run.summary.sync_start_time)
    throw std::runtime_error(fmt::format("{}: the cycle never synchronised with the part (status {}: {}): there is "
                                         "no feedback loop to tune",
                                         base.source, run.summary.status, run.summary.reason));
  return {gains, response(run)};
}

// Whether the belt ever runs forward: the part must reach the detector for there to be a cycle.
bool belt_runs(const cell::ConveyorConfig& c) {
  const bool nominal_holds =
      c.profile != cell::ConveyorConfig::Profile::steps || c.steps.empty() || c.steps.front().time > 0.0;
  if (nominal_holds && c.nominal_speed > 0.0) return true;
  if (c.profile != cell::ConveyorConfig::Profile::steps) return false;
  return std::ranges::any_of(c.steps, [](const cell::SpeedStep& st) { return st.speed > 0.0; });
}

// Oscillates without decaying.
bool oscillates(const Response& r) { return r.growth >= 1.0 && r.period > 0.0; }

}  // namespace

Response response(const sim::RunResult& run) {
  const auto& tr = run.trace;
  const auto ce = tr.column("feedback_error_mm");
  std::vector<double> t, e;
  for (const auto& r : tr.rows) {
    if (std::string_view(r.phase) != "synchronise" || r.values[ce] == 0.0) continue;
    t.push_back(r.time);
    e.push_back(r.values[ce] * 1e-3);
  }
  Response out;
  if (e.size() < 8) return out;
  const std::size_t half = e.size() / 2;
  const std::vector<double> first(e.begin(), e.begin() + static_cast<long>(half)),
      second(e.begin() + static_cast<long>(half), e.end());
  out.offset = mean_of(second);
  const double r1 = rms(first, mean_of(first)), r2 = rms(second, out.offset);
  out.growth = r1 > 0.0 ? r2 / r1 : 0.0;
  const auto [lo, hi] = std::minmax_element(second.begin(), second.end());
  out.ripple = *hi - *lo;
  const auto& controller = run.scenario.controller;
  out.period = oscillation_period(
      second, out.offset, controller.feedback ? controller.feedback->sample_period : controller.timing.sample_period);
  out.settling_time = t.back() - t.front();
  for (std::size_t i = e.size(); i-- > 0;) {
    if (std::abs(e[i] - out.offset) > 0.5e-3) {
      out.settling_time = t[i] - t.front();
      break;
    }
    out.settling_time = 0.0;
  }
  return out;
}

sim::Scenario with_gains(const sim::Scenario& base, const feedback::PidGains& gains) {
  if (!belt_runs(base.plant.conveyor))
    throw config::Error({config::Issue{base.source, 0, "conveyor.speed_mm_s",
                                       "tuning closes the feedback loop while the robot follows a part on the belt: "
                                       "a belt that never runs brings no part to follow"}});
  sim::Scenario s = base;
  auto& controller = s.controller;
  if (!controller.feedback) {
    if (!s.plant.arm.has_joints() || !controller.counter_model || !controller.counter_model->encoders)
      throw config::Error({config::Issue{s.source, 0, "robot.arm",
                                         "tuning closes the feedback loop: it needs a PUMA arm whose controller_model "
                                         "has encoders"}});
    control::FeedbackConfig c;
    c.sample_period = controller.timing.sample_period;
    c.engage_after = controller.timing.total_delay;
    c.limits.max_output = 0.02;
    controller.feedback = c;
    controller.feedback_model = s.plant.arm.model;
  }
  controller.feedback->gains = gains;
  return s;
}

ContinuousCycle tune_continuous_cycle(const sim::Scenario& base) {
  // P only (Ti infinite, Td 0). Bracket the ultimate gain by doubling, then bisect.
  ContinuousCycle out;
  auto p_only = [&](double kc) {
    out.trials.push_back(trial(base, {kc, kInfinity, 0.0}));
    return out.trials.back();
  };
  double lo = 0.0, hi = 0.25;
  while (!oscillates(p_only(hi).response)) {
    lo = hi;
    hi *= 2;
    if (hi > 64) throw std::runtime_error("no oscillation up to Kc = 64: the loop does not reach its ultimate gain");
  }
  for (int i = 0; i < 8; ++i) {
    const double mid = 0.5 * (lo + hi);
    (oscillates(p_only(mid).response) ? hi : lo) = mid;
  }
  out.ku = hi;
  out.pu = p_only(hi).response.period;
  out.pi = {0.45 * out.ku, out.pu / 1.2, 0.0};           // (5.9)
  out.pid = {0.6 * out.ku, out.pu / 2.0, out.pu / 8.0};  // (5.10)
  return out;
}

TrialAndError tune_trial_and_error(const sim::Scenario& base) {
  // 5.3.1: integral and derivative off, Kc from 0.5 doubled until the loop oscillates; half of that
  // is Kc. Then Ti halved from a long time until the response turns underdamped (it oscillates);
  // then Td doubled until the noise grows (the ripple doubles), keeping the last quiet one.
  TrialAndError out;
  auto run = [&](const feedback::PidGains& g) {
    out.trials.push_back(trial(base, g));
    return out.trials.back().response;
  };
  double kc = 0.5;
  while (!oscillates(run({kc, kInfinity, 0.0}))) {
    kc *= 2;
    if (kc > 64) throw std::runtime_error("no oscillation up to Kc = 64");
  }
  out.oscillating_kc = kc;
  kc /= 2;
  double ti = 16.0;
  while (ti > 0.01 && !oscillates(run({kc, ti / 2, 0.0}))) ti /= 2;
  const double quiet = run({kc, ti, 0.0}).ripple;
  double td = 0.0;
  for (double next = 0.005; next < 1.0; next *= 2) {
    if (run({kc, ti, next}).ripple > 2.0 * quiet) break;
    td = next;
  }
  out.chosen = {kc, ti, td};
  return out;
}

}  // namespace workcell::tuning
