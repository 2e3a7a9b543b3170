#include "workcell/robot/answers.hpp"

#include <string>

#include "workcell/geometry/units.hpp"

namespace workcell::robot {

using nlohmann::json;

json vector_json(const Eigen::VectorXd& v, double scale) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i] * scale);
  return out;
}

json matrix_json(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(vector_json(m.row(r).transpose()));
  return out;
}

json pose_json(const Pose& pose) {
  return {{"position_mm", vector_json(pose.position, 1 / units::mm)}, {"rotation", matrix_json(pose.rotation)}};
}

json ik_json(const IkSolutions& all, const ConfigurationFilter& filter) {
  json solutions = json::array();
  for (const IkSolution& s : all) {
    if (!filter.accepts(s.configuration)) continue;
    json sol{{"config", s.configuration.code()},
             {"q_deg", vector_json(s.q, units::to_deg(1.0))},
             {"within_limits", !s.joint_outside_limits.has_value()},
             {"singularity", s.singularity.any() ? json(s.singularity.describe()) : json(nullptr)}};
    if (s.joint_outside_limits) sol["joint_outside_limits"] = *s.joint_outside_limits + 1;
    solutions.push_back(sol);
  }
  json out{{"solutions", solutions}};
  if (all.count == 0) out["failure"] = std::string(describe(all.failure));
  return out;
}

}  // namespace workcell::robot
