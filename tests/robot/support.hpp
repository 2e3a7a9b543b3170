#pragma once
// Shared by the robot tests: the shipped robot files, a modified-DH PUMA, random joint vectors.
#include <filesystem>
#include <random>

#include "support/paths.hpp"
#include "workcell/robot/model.hpp"

namespace workcell::robot::support {

inline std::filesystem::path robot_file(const char* name) {
  return std::filesystem::path(workcell::test::source_dir()) / "robots" / (std::string(name) + ".toml");
}
inline RobotModel puma560() { return load_robot(robot_file("puma560")); }
inline RobotModel puma560_thesis() { return load_robot(robot_file("puma560-thesis")); }

// Craig's PUMA 560 frames (modified DH) with Corke's lengths and made-up but physical mass data,
// including products of inertia, a tool offset and a tilted base: exercises the other convention.
inline RobotModel modified_puma() {
  return parse_robot(R"(
name = "puma560-craig"
convention = "modified"
[base]
xyz_m = [0.1, -0.2, 0.3]
rpy_deg = [0.0, 0.0, 30.0]
[tool]
xyz_m = [0.01, 0.02, 0.1]
rpy_deg = [10.0, -20.0, 5.0]
[torque_limits]
source = "test"
[[joint]]
d_m = 0.0
a_m = 0.0
alpha_deg = 0.0
limits_deg = [-160, 160]
[joint.link]
mass_kg = 3.0
com_m = [0.0, 0.05, 0.1]
inertia_kg_m2 = [0.4, 0.35, 0.3, 0.01, 0.02, -0.01]
[joint.drive]
motor_inertia_kg_m2 = 200e-6
gear_ratio = -62.6111
viscous_nm_s_rad = 1.48e-3
coulomb_nm = [0.395, -0.435]
max_torque_nm = 1.5
[[joint]]
d_m = 0.0
a_m = 0.0
alpha_deg = -90.0
limits_deg = [-200, 200]
[joint.link]
mass_kg = 17.4
com_m = [0.068, 0.006, -0.016]
inertia_kg_m2 = [0.13, 0.524, 0.539, 0.002, -0.001, 0.003]
[joint.drive]
motor_inertia_kg_m2 = 200e-6
gear_ratio = 107.815
viscous_nm_s_rad = 0.817e-3
coulomb_nm = [0.126, -0.071]
max_torque_nm = 1.7
[[joint]]
d_m = 0.15005
a_m = 0.4318
alpha_deg = 0.0
limits_deg = [-200, 200]
[joint.link]
mass_kg = 4.8
com_m = [0.0, -0.070, 0.014]
inertia_kg_m2 = [0.066, 0.0125, 0.086, 0.0, 0.001, 0.0]
[joint.drive]
motor_inertia_kg_m2 = 200e-6
gear_ratio = -53.7063
viscous_nm_s_rad = 1.38e-3
coulomb_nm = [0.132, -0.105]
max_torque_nm = 1.6
[[joint]]
d_m = 0.4318
a_m = 0.0203
alpha_deg = -90.0
limits_deg = [-110, 170]
[joint.link]
mass_kg = 0.82
com_m = [0.0, 0.0, -0.019]
inertia_kg_m2 = [1.8e-3, 1.8e-3, 1.3e-3, 0.0, 0.0, 0.0]
[joint.drive]
motor_inertia_kg_m2 = 33e-6
gear_ratio = 76.0364
viscous_nm_s_rad = 71.2e-6
coulomb_nm = [11.2e-3, -16.9e-3]
max_torque_nm = 0.3
[[joint]]
d_m = 0.0
a_m = 0.0
alpha_deg = 90.0
limits_deg = [-100, 100]
[joint.link]
mass_kg = 0.34
com_m = [0.0, 0.0, 0.0]
inertia_kg_m2 = [0.3e-3, 0.3e-3, 0.4e-3, 0.0, 0.0, 0.0]
[joint.drive]
motor_inertia_kg_m2 = 33e-6
gear_ratio = 71.923
viscous_nm_s_rad = 82.6e-6
coulomb_nm = [9.26e-3, -14.5e-3]
max_torque_nm = 0.28
[[joint]]
d_m = 0.0
a_m = 0.0
alpha_deg = -90.0
sign = -1
offset_deg = 30.0
limits_deg = [-266, 266]
[joint.link]
mass_kg = 0.09
com_m = [0.0, 0.0, 0.032]
inertia_kg_m2 = [0.15e-3, 0.15e-3, 0.04e-3, 0.0, 0.0, 0.0]
[joint.drive]
motor_inertia_kg_m2 = 33e-6
gear_ratio = 76.686
viscous_nm_s_rad = 36.7e-6
coulomb_nm = [3.96e-3, -10.5e-3]
max_torque_nm = 0.27
)",
                     "modified_puma");
}

inline Joints random_joints(std::mt19937& rng, const RobotModel& m) {
  Joints q;
  for (int i = 0; i < kJoints; ++i) {
    const auto& j = m.joints[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
  }
  return q;
}

inline Joints random_vector(std::mt19937& rng, double amplitude) {
  Joints v;
  for (int i = 0; i < kJoints; ++i) v[i] = std::uniform_real_distribution<double>(-amplitude, amplitude)(rng);
  return v;
}

inline Joints degrees(double a, double b, double c, double d, double e, double f) {
  Joints q;
  q << a, b, c, d, e, f;
  return q * (3.14159265358979323846 / 180.0);
}

}  // namespace workcell::robot::support
