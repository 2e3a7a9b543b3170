#include "workcell/plant/arm_factory.hpp"

#include <stdexcept>

#include "workcell/plant/cartesian_point_arm.hpp"
#include "workcell/plant/puma_arm.hpp"

namespace workcell::plant {

std::string_view to_string(ArmKind kind) {
  switch (kind) {
    case ArmKind::cartesian_point: return "cartesian-point";
    case ArmKind::kinematic: return "kinematic";
    case ArmKind::dynamic: return "dynamic";
  }
  return "?";
}

std::unique_ptr<Arm> make_arm(const ArmConfig& c) {
  if (c.kind == ArmKind::cartesian_point) return std::make_unique<CartesianPointArm>();
  if (!c.model || !c.controller_model) throw std::invalid_argument("a PUMA arm needs its model and controller model");
  ArmOptions options;
  options.configuration = c.posture;
  if (c.kind == ArmKind::kinematic) return std::make_unique<KinematicArm>(*c.model, *c.controller_model, options);
  ServoOptions servo;
  servo.payload.mass = c.payload;
  return std::make_unique<DynamicArm>(*c.model, *c.controller_model, options, servo);
}

}  // namespace workcell::plant
