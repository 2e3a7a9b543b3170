#pragma once
// The physical arm as the (simulated) motion controller drives it. The controller hands it one
// Cartesian tool setpoint per fine step; the arm moves (exactly, or through its joint servos and
// dynamics) and reports where its tool really is and how it is turned. Implementations: CartesianPointArm (a point that
// follows the setpoints) and the PUMA 560 arms built on the robot module.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "workcell/geometry/vector.hpp"
#include "workcell/robot/counters.hpp"
#include "workcell/robot/types.hpp"

namespace workcell::plant {

// Where the tool should be: its position, and its rotation about the base z from the orientation it
// had at reset (rad, counter-clockwise seen from above).
struct ToolPose {
  Vec3 position = Vec3::Zero();
  double rotation = 0.0;
};

class Arm {
 public:
  virtual ~Arm() = default;
  virtual std::string_view name() const = 0;
  // Puts the arm at rest with its tool at `tool_position` (cell frame = robot base frame, metres).
  // Returns a reason when the arm cannot be there (out of reach, joint limits).
  virtual std::optional<std::string> reset(const Vec3& tool_position) = 0;
  // Follows `setpoint` for one fine step of `dt` seconds. When it cannot (joint limit, singularity,
  // torque saturation it cannot ride out) it stops, holds, and fault() says why; further steps hold.
  virtual void step(const ToolPose& setpoint, double dt) = 0;
  virtual Vec3 tool_position() const = 0;  // true tool position, metres
  // True rotation of the tool about the base z from its orientation at reset, rad.
  virtual double tool_rotation() const = 0;
  virtual std::optional<std::string> fault() const = 0;

  // Extra trace columns (e.g. joint angles, counter readings, torques) and their current values,
  // in the same order; the trace appends them to every row.
  virtual std::vector<std::string> trace_columns() const { return {}; }
  virtual void append_trace_values(std::vector<double>& /*row*/) const {}

  // The joint counter board, for arms with joint encoders (nullptr otherwise), and the DH angles its
  // counters were preset at.
  virtual const robot::JointCounters* counters() const { return nullptr; }
  virtual robot::Joints counter_start() const { return robot::Joints::Zero(); }
};

}  // namespace workcell::plant
