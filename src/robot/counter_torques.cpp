#include "workcell/robot/counter_torques.hpp"

#include <stdexcept>

#include "workcell/robot/differentiation.hpp"

namespace workcell::robot {

namespace {

// The joint coordinates the counters read at each sample.
std::vector<Joints> counter_positions(const RobotModel& counter_model, const Joints& counter_start,
                                      const std::vector<CounterRegisters>& samples) {
  if (!counter_model.encoders) throw std::invalid_argument(counter_model.name + " has no joint encoders");
  if (samples.size() < 2) throw std::invalid_argument("torques from counters need at least two samples");
  std::vector<Joints> position;
  position.reserve(samples.size());
  CounterReader reader(*counter_model.encoders, samples.front());
  for (const auto& regs : samples) {
    Joints theta = reader.read(regs);
    if (counter_model.coupling) theta = counter_model.coupling->compensate(theta, counter_start);
    position.push_back(counter_model.joint_coordinates(theta));
  }
  return position;
}

}  // namespace

void for_each_torque_from_counters(const RobotModel& counter_model, const Joints& counter_start,
                                   const Dynamics& dynamics, const std::vector<CounterRegisters>& samples,
                                   double period, const std::function<void(std::size_t, const Joints&)>& use) {
  const auto position = counter_positions(counter_model, counter_start, samples);
  for (std::size_t k = 0; k < position.size(); ++k) {
    const auto d = differentiate_at(position, k, period);
    use(k, dynamics.inverse(position[k], d.velocity, d.acceleration));
  }
}

}  // namespace workcell::robot
