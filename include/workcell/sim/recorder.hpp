#pragma once
// The record of a run: one trace row per sample and the summary, from the controller's status and
// events and the plant's truth. The same for a run in one process and for a controller whose plant
// is behind a link (the cell emulator then sends its truth beside the sensor data).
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

  // Every fine step, after the controller's releases of that step.
  void fine_step(double t, const PlantTruth& truth);
  // Every sample period, after fine_step(): a trace row. False once the run is over (the robot at
  // rest after the cycle ended).
  bool sample(double t, const PlantTruth& truth, std::span<const double> arm_values,
              const robot::CounterRegisters* registers);
  // The summary; `counter_start`: the joint counters' preset (for the torques), when there are
  // counters.
  RunResult finish(const PlantDetails& details, const std::optional<robot::Joints>& counter_start);

 private:
  const Scenario scenario_;
  const control::Controller& controller_;
  const double tau_a_, dt_;
  RunResult result_;
  std::vector<robot::CounterRegisters> registers_;  // one reading per sample, for the torques
  bool capture_seen_ = false;
  std::optional<double> interception_time_, end_time_;
  std::optional<double> interception_miss_;
  std::optional<double> last_tracking_sample_;  // last sample before synchronisation proper
  std::optional<double> sync_start_;            // the effector reaches the first synchronisation command
  std::optional<Vec3> sync_start_point_;
};

}  // namespace workcell::sim
