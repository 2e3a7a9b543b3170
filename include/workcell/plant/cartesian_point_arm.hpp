#pragma once
// The simplest arm: a point that is wherever the motion controller's setpoint says. Useful to
// study the path models apart from the arm's kinematics and dynamics. It turns as it is told.
#include "workcell/plant/arm.hpp"

namespace workcell::plant {

class CartesianPointArm final : public Arm {
 public:
  std::string_view name() const override { return "cartesian-point"; }
  std::optional<std::string> reset(const Vec3& tool_position) override {
    position_ = tool_position;
    rotation_ = 0.0;
    return std::nullopt;
  }
  void step(const ToolPose& setpoint, double /*dt*/) override {
    position_ = setpoint.position;
    rotation_ = setpoint.rotation;
  }
  Vec3 tool_position() const override { return position_; }
  double tool_rotation() const override { return rotation_; }
  std::optional<std::string> fault() const override { return std::nullopt; }

 private:
  Vec3 position_ = Vec3::Zero();
  double rotation_ = 0.0;
};

}  // namespace workcell::plant
