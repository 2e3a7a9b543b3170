#pragma once
// The physical arm of a plant, by kind: a point that follows the setpoints, or the PUMA 560 whose
// joints follow them exactly or through servos and dynamics. The real arm and the motion
// controller's nominal model are separate robot files (tools included), so the motion controller's
// inverse kinematics may be slightly wrong, as a real one is.
#include <memory>
#include <optional>
#include <string_view>

#include "workcell/plant/arm.hpp"
#include "workcell/robot/kinematics.hpp"
#include "workcell/robot/model.hpp"

namespace workcell::plant {

enum class ArmKind { cartesian_point, kinematic, dynamic };
std::string_view to_string(ArmKind kind);

struct ArmConfig {
  ArmKind kind = ArmKind::cartesian_point;
  std::optional<robot::RobotModel> model;             // the real arm (PUMA kinds)
  std::optional<robot::RobotModel> controller_model;  // the motion controller's nominal model
  robot::Configuration posture{true, true, true};     // chosen at reset and kept
  double payload = 0.0;                               // kg (dynamic arm)
  bool has_joints() const { return kind != ArmKind::cartesian_point; }
};

// Throws std::invalid_argument when the arm cannot be built from its models.
std::unique_ptr<Arm> make_arm(const ArmConfig& config);

}  // namespace workcell::plant
