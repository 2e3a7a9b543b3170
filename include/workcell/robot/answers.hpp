#pragma once
// The kinematics' answers as JSON, in mm and degrees (docs/cli.md#units): what `workcell robot fk`
// and `robot ik` print and the Python module returns.
#include <nlohmann/json.hpp>

#include "workcell/robot/kinematics.hpp"

namespace workcell::robot {

// A vector's values times `scale`, and a matrix as a list of its rows.
nlohmann::json vector_json(const Eigen::VectorXd& v, double scale = 1.0);
nlohmann::json matrix_json(const Eigen::MatrixXd& m);

// {"position_mm": [x, y, z], "rotation": [[row], [row], [row]]} in the base frame.
nlohmann::json pose_json(const Pose& pose);

// {"solutions": [{"config", "q_deg", "within_limits", "singularity", ["joint_outside_limits" (1-based)]}]}
// of the configurations `filter` accepts, with "failure" when the pose has none at all.
nlohmann::json ik_json(const IkSolutions& all, const ConfigurationFilter& filter);

}  // namespace workcell::robot
