#pragma once
// The record of a run: one trace row per sample (thinned to at most output.trace_rows rows, so a
// long run's record stays small: docs/formats.md) and the summary, from the controller's status and
// events and the plant's truth. The same for a run in one process and for a controller whose plant
// is behind a link (the cell emulator then sends its truth beside the sensor data).
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "workcell/control/controller.hpp"
#include "workcell/robot/counters.hpp"
#include "workcell/sim/plant.hpp"
#include "workcell/sim/simulation.hpp"

namespace workcell::sim {

class Recorder {
 public:
  // `arm_columns`: the arm's extra trace columns; `total_delay`: the robot's real τa.
  Recorder(const Scenario& scenario, const control::Controller& controller, std::vector<std::string> arm_columns,
           double total_delay, double fine_step);

  // Every fine step, after the controller's releases of that step. `truth()` gives the plant's
  // truth; it is asked for only on the few steps that record something (an arm's forward
  // kinematics is most of a simulated fine step).
  void fine_step(double t, const std::function<PlantTruth()>& truth);
  // Every sample period, after fine_step(): a trace row. False once the run is over (the robot at
  // rest after the cycle ended).
  bool sample(double t, const PlantTruth& truth, std::span<const double> arm_values,
              const robot::CounterRegisters* registers);
  // The summary; `counter_start`: the joint counters' preset (for the torques), when there are
  // counters.
  RunResult finish(const PlantDetails& details, const std::optional<robot::Joints>& counter_start);

 private:
  // Adds a sample's row to the trace, thinning it when it is full (output.trace_rows).
  void keep(Trace::Row row);
  void add_error(double e);  // m, a synchronisation sample after settling
  SyncErrorStats error_stats() const;

  const Scenario scenario_;
  const control::Controller& controller_;
  const double tau_a_, dt_;
  RunResult result_;
  std::int64_t samples_ = 0;                        // sample periods recorded so far
  std::vector<robot::CounterRegisters> registers_;  // one reading per sample, for the torques
  std::vector<double> register_times_;              // s, when each was read
  // The synchronisation error's statistics, summed as the samples come (the trace may be thinned).
  struct ErrorSums {
    double sum = 0, sum2 = 0, lo = 0, hi = 0;
    SyncErrorStats stats;
  } error_;
  bool capture_seen_ = false;
  std::optional<double> interception_time_, end_time_;
  std::optional<double> interception_miss_;
  std::optional<double> last_tracking_sample_;  // last sample before synchronisation proper
  std::optional<double> sync_start_;            // the effector reaches the first synchronisation command
  std::optional<Vec3> sync_start_point_;
};

}  // namespace workcell::sim
