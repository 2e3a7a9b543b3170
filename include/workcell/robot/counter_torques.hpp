#pragma once
// Joint torques the thesis's way (4.4.2): joint positions as the counter board reads them
// (quantised, with the wrist coupling compensated, appendix H), differentiated with the 5-point
// formula (appendix F), then Newton–Euler inverse dynamics (appendix G) with the arm's inertial data.
#include <cstddef>
#include <functional>
#include <vector>

#include "workcell/robot/counters.hpp"
#include "workcell/robot/dynamics.hpp"

namespace workcell::robot {

// `counter_model` holds the encoders and coupling (the controller's model); `counter_start` the DH
// angles the counters were preset at; `dynamics` the arm's inertial model. Samples are `period`
// apart. Each sample's joint torques (N·m) go to `use(k, torque)` in order; only the joint
// positions are held, so a long run's record needs little more than its counters. Throws
// std::invalid_argument when the counter model has no encoders or fewer than two samples.
void for_each_torque_from_counters(const RobotModel& counter_model, const Joints& counter_start,
                                   const Dynamics& dynamics, const std::vector<CounterRegisters>& samples,
                                   double period, const std::function<void(std::size_t, const Joints&)>& use);

}  // namespace workcell::robot
