#include "workcell/robot/kinematics.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "walk.hpp"

namespace workcell::robot {

namespace {

constexpr double kAxisTolerance = 1e-9;  // rad, and m for the distances between axes

struct Closest {
  Vec3 on_first;
  Vec3 on_second;
  double distance;
};

// Closest points of two non-parallel lines given by a point and a unit direction.
Closest closest_points(const Vec3& p1, const Vec3& d1, const Vec3& p2, const Vec3& d2) {
  const Vec3 w0 = p1 - p2;
  const double b = d1.dot(d2), d = d1.dot(w0), e = d2.dot(w0);
  const double denom = 1.0 - b * b;
  const double t1 = (b * e - d) / denom, t2 = (e - b * d) / denom;
  const Vec3 a = p1 + t1 * d1, c = p2 + t2 * d2;
  return {a, c, (a - c).norm()};
}

Vec3 across(const Vec3& v, const Vec3& axis) { return v - axis * axis.dot(v); }

// The world geometry the posture and singularity definitions use (docs/robot.md).
struct Posture {
  Vec3 axis2, elbow_point, wrist, axis4, axis5, axis6;
};

Posture posture_of(const Chain& chain, const Joints& q, const Vec3& wrist_in_tool) {
  std::array<Pose, kJoints> f;
  Pose tool;
  chain.frames(q, f, tool);
  const Joints& sign = chain.sign();
  return {sign[1] * f[1].rotation.col(2), f[2].position,
          tool * wrist_in_tool,           sign[3] * f[3].rotation.col(2),
          sign[4] * f[4].rotation.col(2), sign[5] * f[5].rotation.col(2)};
}

}  // namespace

std::string Configuration::code() const { return {right ? 'r' : 'l', up ? 'u' : 'd', flip ? 'f' : 'n'}; }

ConfigurationFilter ConfigurationFilter::parse(std::string_view letters) {
  ConfigurationFilter f;
  auto set = [&](std::optional<bool>& slot, bool value, char letter) {
    if (slot && *slot != value)
      throw std::invalid_argument(
          fmt::format("configuration \"{}\": '{}' contradicts an earlier letter", letters, letter));
    slot = value;
  };
  for (const char ch : letters) {
    switch (ch) {
      case 'l': set(f.right, false, ch); break;
      case 'r': set(f.right, true, ch); break;
      case 'u': set(f.up, true, ch); break;
      case 'd': set(f.up, false, ch); break;
      case 'n': set(f.flip, false, ch); break;
      case 'f': set(f.flip, true, ch); break;
      default:
        throw std::invalid_argument(fmt::format(
            "configuration \"{}\": unknown letter '{}'; expected l/r (arm), u/d (elbow), n/f (wrist)", letters, ch));
    }
  }
  return f;
}

bool ConfigurationFilter::accepts(const Configuration& c) const {
  return (!right || *right == c.right) && (!up || *up == c.up) && (!flip || *flip == c.flip);
}

std::string Singularity::describe() const {
  std::string out;
  auto add = [&](std::string s) { out += (out.empty() ? "" : "; ") + s; };
  if (near_wrist) add(fmt::format("near the wrist singularity (axes 4 and 6 at sin {:.4f})", wrist));
  if (near_elbow) add(fmt::format("near the elbow singularity (arm stretched or folded, sin {:.4f})", elbow));
  if (near_shoulder)
    add(fmt::format("near the shoulder singularity (wrist centre {:.1f} mm from the plane of axes 1 and 2)",
                    shoulder_m * 1e3));
  return out;
}

Kinematics::Kinematics(const RobotModel& model) : model_(model), chain_(model) {
  std::array<Pose, kJoints> frames;
  Pose home;
  chain_.frames(Joints::Zero(), frames, home);
  for (std::size_t i = 0; i < kJoints; ++i) {
    axis_[i] = chain_.sign()[static_cast<int>(i)] * frames[i].rotation.col(2);
    point_[i] = frames[i].position;
  }
  home_inverse_ = home.inverse();
  auto reject = [&](const std::string& why) {
    throw std::invalid_argument(
        fmt::format("{} ({}): not a PUMA-type arm, which the closed-form inverse kinematics needs: {}", model.name,
                    model.source, why));
  };
  if (axis_[0].cross(Vec3::UnitZ()).norm() > kAxisTolerance) reject("joint 1 is not vertical");
  if (std::abs(axis_[0].dot(axis_[1])) > kAxisTolerance) reject("joints 1 and 2 are not at right angles");
  const Closest s = closest_points(point_[0], axis_[0], point_[1], axis_[1]);
  if (s.distance > kAxisTolerance) reject(fmt::format("axes 1 and 2 miss each other by {:.3g} m", s.distance));
  shoulder_ = s.on_first;
  if (axis_[1].cross(axis_[2]).norm() > kAxisTolerance) reject("joints 2 and 3 are not parallel");
  if (std::abs(axis_[3].dot(axis_[4])) > kAxisTolerance || std::abs(axis_[4].dot(axis_[5])) > kAxisTolerance)
    reject("the wrist axes are not at right angles");
  const Closest w = closest_points(point_[3], axis_[3], point_[4], axis_[4]);
  const double off_axis_6 = across(w.on_first - point_[5], axis_[5]).norm();
  if (w.distance > kAxisTolerance || off_axis_6 > kAxisTolerance)
    reject(fmt::format("axes 4, 5 and 6 do not meet (by {:.3g} m)", std::max(w.distance, off_axis_6)));
  wrist_home_ = w.on_first;
  wrist_in_tool_ = home_inverse_ * wrist_home_;
  upper_arm_ = across(point_[2] - shoulder_, axis_[1]).norm();
  forearm_ = across(wrist_home_ - point_[2], axis_[2]).norm();
  if (upper_arm_ < kAxisTolerance || forearm_ < kAxisTolerance) reject("the upper arm or forearm has no length");
  prepare_inverse();
}

Pose Kinematics::forward(const Joints& q) const { return chain_.tool_pose(q); }

Mat6 Kinematics::jacobian(const Joints& q) const {
  Joints c, s;
  chain_.trig(q, c, s);
  std::array<Vec3, kJoints> axis, origin;
  const Pose tool = detail::walk(chain_, c, s, [&](int i, const Mat3& r, const Vec3& p) {
    axis[static_cast<std::size_t>(i)] = chain_.sign()[i] * r.col(2);
    origin[static_cast<std::size_t>(i)] = p;
  });
  Mat6 j;
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    j.block<3, 1>(0, i) = axis[k].cross(tool.position - origin[k]);
    j.block<3, 1>(3, i) = axis[k];
  }
  return j;
}

double Kinematics::manipulability(const Joints& q) const { return std::abs(jacobian(q).determinant()); }

Vec3 Kinematics::wrist_centre(const Joints& q) const { return forward(q) * wrist_in_tool_; }

Singularity Kinematics::classify(double wrist, double elbow, double shoulder, const SingularityThresholds& t) {
  Singularity s;
  s.wrist = wrist;
  s.elbow = elbow;
  s.shoulder_m = shoulder;
  s.near_wrist = wrist < t.wrist;
  s.near_elbow = elbow < t.elbow;
  s.near_shoulder = shoulder < t.shoulder_m;
  return s;
}

Singularity Kinematics::singularity(const Joints& q, const SingularityThresholds& thresholds) const {
  const Posture p = posture_of(chain_, q, wrist_in_tool_);
  const Vec3 to_shoulder = across(shoulder_ - p.elbow_point, p.axis2);
  const Vec3 to_wrist = across(p.wrist - p.elbow_point, p.axis2);
  const double elbow = to_shoulder.cross(to_wrist).norm() / (to_shoulder.norm() * to_wrist.norm());
  const double shoulder = std::abs((p.wrist - shoulder_).dot(axis_[0].cross(p.axis2)));
  return classify(p.axis4.cross(p.axis6).norm(), elbow, shoulder, thresholds);
}

Configuration Kinematics::configuration(const Joints& q) const {
  const Posture p = posture_of(chain_, q, wrist_in_tool_);
  const Vec3 reach = p.wrist - shoulder_;
  const double offset = reach.dot(p.axis2);                   // along axis 2, towards the arm's plane
  const double forward = reach.dot(axis_[0].cross(p.axis2));  // horizontal, across axis 2
  const double vertical = axis_[0].dot(Vec3::UnitZ());        // +-1
  const double bend = (p.elbow_point - shoulder_).cross(reach).dot(p.axis2);
  Configuration c;
  c.right = offset * forward * vertical > 0;
  c.up = bend * forward * vertical < 0;
  c.flip = p.axis4.cross(p.axis6).dot(p.axis5) < 0;
  return c;
}

}  // namespace workcell::robot
