#pragma once
// Scenario files and overrides shared by the simulation tests.
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::sim::test_support {

inline std::string scenario_path(const std::string& name) {
  return workcell::test::source_dir() + "/scenarios/" + name + ".toml";
}

// The thesis cell with the plant exactly as the controller assumes it: no quantisation, no noise,
// no belt speed error, no delay mismatch or scale error, and the Cartesian-point arm (no kinematic
// model error).
// The plant errors of the thesis's cell switched off (ideal_cell keeps the scenario's arm otherwise).
inline const std::vector<std::string>& no_plant_errors() {
  static const std::vector<std::string> o = {"motion_controller.alter_quantum_mm=0.000001",
                                             "belt_encoder.resolution_mm=0.0001", "conveyor.regulation_error_pct=0",
                                             "motion_controller.preparatory_delay_ms=67.3",
                                             "motion_controller.scale_error_pct=0"};
  return o;
}

inline Scenario ideal_cell(double belt_speed_mm_s, double robot_speed_mm_s = 200.0,
                           std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"conveyor.speed_mm_s=" + std::to_string(belt_speed_mm_s),
                                "path.robot_speed_mm_s=" + std::to_string(robot_speed_mm_s),
                                "motion_controller.alter_quantum_mm=0.000001",
                                "belt_encoder.resolution_mm=0.0001",
                                "robot.arm=cartesian-point",
                                "conveyor.regulation_error_pct=0",
                                "motion_controller.preparatory_delay_ms=67.3",
                                "motion_controller.scale_error_pct=0"};
  o.insert(o.end(), extra.begin(), extra.end());
  return load_scenario(scenario_path("thesis-cell-100"), o);
}

}  // namespace workcell::sim::test_support
