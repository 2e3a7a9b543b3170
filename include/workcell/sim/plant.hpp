#pragma once
// The simulated cell a scenario describes, and the controller's ports over it: conveyor, belt
// encoder, workpiece, detector, the robot's motion controller and arm, the joint counters and the
// camera station. It advances on the fine step; the controller (in this process, or behind a link)
// talks to it only through ports().
#include <memory>
#include <optional>

#include "workcell/cell/conveyor.hpp"
#include "workcell/cell/workpiece.hpp"
#include "workcell/control/controller.hpp"
#include "workcell/plant/arm.hpp"
#include "workcell/plant/motion_controller.hpp"
#include "workcell/sim/plant_ports.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::sim {

// What the simulation knows and a real cell does not: for the record (trace and summary).
struct PlantTruth {
  double belt_position = 0.0;  // m
  double belt_speed = 0.0;     // m/s
  Vec3 part_target = Vec3::Zero();
  Vec3 effector = Vec3::Zero();    // the arm's true tool position
  double part_theta = 0.0;         // rad, the part's true orientation on the belt
  double effector_rotation = 0.0;  // rad, the arm's true tool rotation about the base z (Arm::tool_rotation)
};

// The plant's own words for a refusal or fault, for the summary.
struct PlantDetails {
  std::string vision_refusal;
  std::string robot_fault;
};

class Plant {
 public:
  // Throws std::invalid_argument when the arm cannot stand at the controller's home.
  explicit Plant(const Scenario& scenario);
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Sets what the sensors see at time t (the detector may fire).
  void observe(double t);
  // Moves the conveyor and the arm on to t + dt.
  void advance(double t, double dt);
  control::ControllerPorts ports();

  PlantTruth truth() const;
  PlantDetails details() const;
  plant::MotionController& motion_controller() { return motion_controller_; }
  const plant::Arm& arm() const { return *arm_; }
  const CameraView& view() const { return view_; }
  SimulatedCamera& camera() { return camera_; }
  const SimulatedBeltSensor& belt() const { return belt_; }
  const SimulatedEncoderBoard* encoders() const { return encoders_ ? &*encoders_ : nullptr; }

 private:
  cell::Conveyor conveyor_;
  const cell::BeltEncoder encoder_;
  const cell::Workpiece part_;
  double part_theta_;
  cell::Detector detector_;
  plant::MotionController motion_controller_;
  std::unique_ptr<plant::Arm> arm_;
  CameraView view_;
  SimulatedRobotPort robot_port_;
  SimulatedBeltSensor belt_;
  SimulatedCamera camera_;
  std::optional<SimulatedEncoderBoard> encoders_;
  std::optional<cell::PartDrift> drift_;
  cell::DriftOffset drift_now_;
  std::optional<SimulatedWristCamera> wrist_;
};

}  // namespace workcell::sim
