#include "workcell/sim/plant.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "workcell/plant/arm_factory.hpp"

namespace workcell::sim {

Plant::Plant(const Scenario& s)
    : conveyor_(s.plant.conveyor),
      encoder_(s.plant.encoder_resolution, s.plant.encoder_resolution * (1.0 + s.plant.encoder_scale_error)),
      part_(s.plant.workpiece, s.plant.conveyor.centreline_y, s.plant.conveyor.surface_z),
      detector_(s.plant.camera.station_x + s.plant.camera.detector_offset),
      motion_controller_(s.plant.motion_controller, s.controller.cycle.home),
      arm_(plant::make_arm(s.plant.arm)),
      robot_port_(motion_controller_, *arm_),
      belt_(conveyor_, encoder_),
      camera_(s, view_) {
  if (auto why = arm_->reset(s.controller.cycle.home)) throw std::invalid_argument(fmt::format("robot home: {}", *why));
  if (arm_->counters()) encoders_.emplace(*arm_, s.plant.encoder_delay);
  view_.part_theta = s.plant.workpiece.theta;
}

void Plant::observe(double t) {
  view_.detection.reset();
  if (const auto e = detector_.update(t, part_.leading_edge_x(conveyor_.position()), conveyor_.position()))
    view_.detection = plant::CameraPort::DetectorEvent{e->time, e->belt_position};
  view_.belt_position = conveyor_.position();
  view_.belt_speed = conveyor_.speed();
  view_.belt_counts = belt_.counts();
  view_.part_target = part_.target(conveyor_.position());
  if (encoders_) encoders_->sample(t);
}

void Plant::advance(double t, double dt) {
  conveyor_.advance(t + dt);
  arm_->step(motion_controller_.setpoint(t + dt), dt);
}

control::ControllerPorts Plant::ports() { return {robot_port_, belt_, camera_, encoders_ ? &*encoders_ : nullptr}; }

PlantTruth Plant::truth() const {
  return {conveyor_.position(), conveyor_.speed(), part_.target(conveyor_.position()), arm_->tool_position()};
}

PlantDetails Plant::details() const { return {camera_.refusal_detail(), arm_->fault().value_or("")}; }

}  // namespace workcell::sim
