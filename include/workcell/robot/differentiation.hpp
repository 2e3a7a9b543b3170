#pragma once
// Joint velocities and accelerations from joint positions sampled every `period` seconds (thesis
// appendix F): the 5-point central formula where four neighbours exist, the 2-point formula at the
// first two and last two samples. Accelerations apply the same rule to the velocities.
#include <span>
#include <vector>

#include "workcell/robot/types.hpp"

namespace workcell::robot {

// Sample k's velocity and acceleration, from the positions around it (four on either side), so a
// long record needs no sequences of velocities. Needs k < positions.size() and at least two
// samples; throws std::invalid_argument otherwise or for a period <= 0.
struct JointDerivative {
  Joints velocity, acceleration;
};
JointDerivative differentiate_at(std::span<const Joints> positions, std::size_t k, double period);

// The velocities of one sequence of numbers.
std::vector<double> derivative(std::span<const double> samples, double period);

}  // namespace workcell::robot
