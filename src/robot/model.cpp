#include "workcell/robot/model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "workcell/config/data_directory.hpp"

namespace workcell::robot {

Pose Pose::from_xyz_rpy(const Vec3& xyz, const Vec3& rpy) {
  const Mat3 r = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                  Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                     .toRotationMatrix();
  return {r, xyz};
}

Joints RobotModel::dh_angles(const Joints& q) const {
  Joints theta;
  for (int i = 0; i < kJoints; ++i) {
    const auto& j = joints[static_cast<std::size_t>(i)];
    theta[i] = j.sign * q[i] + j.offset;
  }
  return theta;
}

Joints RobotModel::joint_coordinates(const Joints& theta) const {
  Joints q;
  for (int i = 0; i < kJoints; ++i) {
    const auto& j = joints[static_cast<std::size_t>(i)];
    q[i] = (theta[i] - j.offset) * j.sign;  // sign is +-1, its own inverse
  }
  return q;
}

Joints RobotModel::lower_limits() const {
  Joints l;
  for (int i = 0; i < kJoints; ++i) l[i] = joints[static_cast<std::size_t>(i)].lower;
  return l;
}

Joints RobotModel::upper_limits() const {
  Joints u;
  for (int i = 0; i < kJoints; ++i) u[i] = joints[static_cast<std::size_t>(i)].upper;
  return u;
}

std::optional<int> RobotModel::joint_outside_limits(const Joints& q) const {
  for (int i = 0; i < kJoints; ++i) {
    const auto& j = joints[static_cast<std::size_t>(i)];
    if (!(q[i] >= j.lower && q[i] <= j.upper)) return i;
  }
  return std::nullopt;
}

std::optional<Joints> RobotModel::pose(std::string_view pose_name) const {
  for (const auto& p : poses)
    if (p.name == pose_name) return p.q;
  return std::nullopt;
}

Joints RobotModel::max_joint_torque() const {
  if (!drives) throw std::invalid_argument(name + ": the robot file has no drive data ([joint.drive])");
  Joints t;
  for (int i = 0; i < kJoints; ++i) {
    const auto& d = (*drives)[static_cast<std::size_t>(i)];
    t[i] = std::abs(d.gear_ratio) * d.max_torque;
  }
  return t;
}

Joints WristCoupling::compensate(const Joints& encoder, const Joints& start) const {
  const double d4 = encoder[3] - start[3];
  const double d5 = encoder[4] - start[4];
  Joints joint = encoder;
  joint[4] = encoder[4] - d4 * c45;
  joint[5] = encoder[5] - (d4 * c46 + d5 * c56);
  return joint;
}

Joints WristCoupling::couple(const Joints& joint, const Joints& start) const {
  const double d4 = joint[3] - start[3];
  Joints encoder = joint;
  encoder[4] = joint[4] + d4 * c45;
  const double d5 = encoder[4] - start[4];  // appendix H's delta-theta5 is taken on the encoder reading
  encoder[5] = joint[5] + d4 * c46 + d5 * c56;
  return encoder;
}

std::filesystem::path robots_directory() { return config::data_directory().path / "robots"; }

namespace {

// "puma560" rather than "puma560.toml" or "robots/puma560.toml".
bool is_robot_name(std::string_view name_or_path) {
  const std::filesystem::path as_path(name_or_path);
  return !name_or_path.empty() && as_path.filename() == as_path && as_path.extension() != ".toml";
}

// The robot file of that name in `directory`, or an error saying there is none.
std::filesystem::path robot_of_name(std::string_view name, const std::filesystem::path& directory) {
  std::error_code ec;
  const auto candidate = directory / (std::string(name) + ".toml");
  if (is_robot_name(name) && std::filesystem::is_regular_file(candidate, ec)) return candidate;
  throw std::invalid_argument("robot \"" + std::string(name) + "\": no such file, and no robot of that name in " +
                              directory.string());
}

}  // namespace

std::filesystem::path resolve_robot(std::string_view name_or_path, const std::filesystem::path& directory) {
  const std::filesystem::path as_path(name_or_path);
  std::error_code ec;
  if (std::filesystem::is_regular_file(as_path, ec)) return as_path;
  return robot_of_name(name_or_path, directory);
}

std::filesystem::path resolve_named_robot(std::string_view name_or_path, const std::filesystem::path& naming_file) {
  if (is_robot_name(name_or_path)) return robot_of_name(name_or_path, robots_directory());
  return config::resolve_named_file(naming_file, name_or_path);
}

}  // namespace workcell::robot
