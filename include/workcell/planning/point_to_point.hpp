#pragma once
// Straight moves between fixed points (return home, go to a waiting position), as increments per
// sample with a speed and an acceleration limit, starting from the robot's current velocity so the
// hand-over from synchronisation is smooth.
#include <optional>
#include <string>
#include <string_view>

#include "workcell/geometry/vector.hpp"
#include "workcell/planning/joint_limits.hpp"

namespace workcell::planning {

struct MoveLimits {
  double speed = 0.2;         // m/s
  double acceleration = 1.0;  // m/s²
};

class PointToPoint {
 public:
  PointToPoint(const MoveLimits& limits, double sample_period) : limits_(limits), period_(sample_period) {}
  void start(const Vec3& velocity) {
    velocity_ = velocity;
    arrived_ = false;
  }
  // The increment that moves the command toward `goal`; the last one lands on it exactly.
  Vec3 step(const Vec3& command, const Vec3& goal);
  bool arrived() const { return arrived_; }

 private:
  MoveLimits limits_;
  double period_;
  Vec3 velocity_ = Vec3::Zero();
  bool arrived_ = false;
};

// A move's limits fitted to the arm's joint limits. The return starts wherever synchronisation or an
// abort left the arm, at whatever velocity, so a Cartesian speed and acceleration that suit most of
// the cell can ask a joint for more than it has (near the edge of the reach, or with a payload).
// The fit scales the move in time, speed × s and acceleration × s², s in [kSlowestScale, 1], and
// keeps the largest s (by bisection, to 1 %) at which the move, stepped exactly as PointToPoint
// steps it from `velocity`, keeps every joint within its velocity and torque limits and the arm
// within reach at every sample.
struct FittedMove {
  static constexpr double kSlowestScale = 0.05;
  MoveLimits limits;
  double scale = 1.0;
  std::optional<JointLimitExcess> at_full_scale;  // the first excess of the move as given; none: none
  double at_full_scale_time = 0.0;                // s into the move
  bool feasible = true;                           // false: even the slowest scale exceeds a limit
};
FittedMove fit_to_joint_limits(const MoveLimits& limits, double sample_period, const Vec3& from, const Vec3& velocity,
                               const Vec3& goal, const JointLimitCheck& check);

// "the return ran at 62 % of its speed limits (…): at its full speed (…) it reaches joint 2 at …",
// for the record; `move` names it. Empty when the move kept its limits.
std::string describe(const FittedMove& fit, std::string_view move = "the return");

}  // namespace workcell::planning
