#pragma once
// Tuning the overall feedback loop in simulation (thesis 5.3.1): the continuous-cycle method of
// Ziegler and Nichols, run automatically (raise Kc until the loop oscillates without decaying, read
// Ku and Pu, apply (5.9) for PI and (5.10) for PID), and the trial-and-error method.
#include <string>
#include <vector>

#include "workcell/feedback/pid.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"

namespace workcell::tuning {

// How the loop's measured error e_x behaves once it is closed, over the synchronisation.
struct Response {
  double growth = 0.0;         // RMS of the mean-free error in the second half over the first: ≥ 1 does not decay
  double period = 0.0;         // s, of its oscillation (0 when none is seen)
  double offset = 0.0;         // m, mean error over the second half (steady offset)
  double ripple = 0.0;         // m, peak-to-peak over the second half
  double settling_time = 0.0;  // s after the loop closed until |e − offset| stays within 0.5 mm
};
Response response(const sim::RunResult& run);

// The scenario with its feedback gains replaced (the loop enabled with the scenario's timing, or the
// defaults when it has none). Throws config::Error when the scenario's arm cannot close the loop or its
// belt never runs.
sim::Scenario with_gains(const sim::Scenario& base, const feedback::PidGains& gains);

struct Trial {
  feedback::PidGains gains;
  Response response;
};

struct ContinuousCycle {
  double ku = 0.0;             // ultimate gain
  double pu = 0.0;             // s, ultimate period
  feedback::PidGains pi, pid;  // (5.9) and (5.10)
  std::vector<Trial> trials;
};
ContinuousCycle tune_continuous_cycle(const sim::Scenario& base);

struct TrialAndError {
  double oscillating_kc = 0.0;  // the doubled Kc at which the loop first oscillated
  feedback::PidGains chosen;
  std::vector<Trial> trials;
};
TrialAndError tune_trial_and_error(const sim::Scenario& base);

}  // namespace workcell::tuning
