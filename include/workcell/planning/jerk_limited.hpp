#pragma once
// The jerk-limited path model (docs/jerk_limited.md): every sample it re-plans, from its own
// commanded position, velocity and acceleration, the time-optimal trajectory under Cartesian
// velocity, acceleration and jerk limits that meets the predicted part with the part's velocity
// and no acceleration, applies the plan's first sample, and synchronises as the MT model does once
// it has arrived.
#include <array>
#include <memory>
#include <optional>

#include "workcell/planning/joint_limits.hpp"
#include "workcell/planning/path_model.hpp"

namespace workcell::planning {

// One axis in the belt-relative frame: the target is at rest at 0.
struct AxisState {
  double position = 0.0;      // m
  double velocity = 0.0;      // m/s
  double acceleration = 0.0;  // m/s²
};

struct AxisLimits {
  double min_velocity = 0.0;  // m/s, relative: −V_r minus the target's velocity
  double max_velocity = 0.0;  // m/s, relative: V_r minus the target's velocity
  double acceleration = 0.0;  // |a| bound, m/s², of the change to the peak velocity (the departure)
  double jerk = 0.0;          // |j| bound, m/s³, of the same
  // The bounds of the final change, from the peak velocity to rest on the target (the arrival).
  double arrival_acceleration = acceleration;  // m/s²
  double arrival_jerk = jerk;                  // m/s³
};

// A time-optimal profile to rest at 0: constant-jerk segments (reach a peak velocity, cruise,
// come to rest), after which the axis stays at rest.
struct JerkProfile {
  struct Segment {
    double jerk = 0.0;      // m/s³
    double duration = 0.0;  // s
  };
  std::array<Segment, 7> segments{};
  double duration() const;
  // The state `time` after `start`, integrated exactly.
  AxisState at(const AxisState& start, double time) const;
};

// The minimum-time profile from `start` to (0, 0, 0) (Berscheid & Kröger's step 1 for one axis),
// the change to the peak velocity under the departure bounds and the change to rest under the
// arrival bounds. Needs min_velocity < 0 < max_velocity and |start.acceleration| ≤ the departure
// acceleration bound; a start velocity outside the bounds is brought back inside at full acceleration.
JerkProfile plan_to_rest(const AxisState& start, const AxisLimits& limits);

struct JerkLimitedConfig {
  double robot_speed = 0.2;   // V_r, m/s: the bound on each axis's speed
  double acceleration = 1.0;  // m/s², each axis, arriving on the part
  double jerk = 10.0;         // m/s³, each axis, arriving on the part
  ControllerTiming timing;
  // Each axis until its plan reaches its peak velocity (leaving home, cruising): the meeting's
  // joint-1 transient is the arrival's, so the departure may be harder (docs/jerk_limited.md).
  double departure_acceleration = acceleration;  // m/s²
  double departure_jerk = jerk;                  // m/s³
  // The arm's joint velocity and torque limits, checked along the first plan of each interception
  // and along every re-plan for a target speed that has moved by more than the landing tolerance
  // since the last plan checked: a plan that exceeds one is refused (Refusal::Code::joint_limit;
  // after the robot has moved, the cycle aborts and returns). None: not checked.
  std::shared_ptr<const JointLimitCheck> joint_limits = nullptr;
};

class JerkLimitedModel final : public PathModel {
 public:
  explicit JerkLimitedModel(const JerkLimitedConfig& config) : config_(config) {}
  std::string_view name() const override { return "jerk-limited"; }
  void reset() override;
  PathStep step(const PathInput& in) override;
  std::vector<std::pair<std::string, double>> parameters() const override;
  // Plans checked against the joint limits since the last reset.
  int plans_checked() const { return plans_checked_; }

 private:
  std::optional<Refusal> check_joints(const std::array<AxisState, 3>& rel, const std::array<JerkProfile, 3>& plan,
                                      const Vec3& target, const Vec3& target_velocity, double duration) const;

  JerkLimitedConfig config_;
  bool synchronising_ = false;
  // The target speed of the last plan checked against the joint limits; none before the first.
  std::optional<double> checked_speed_;
  int plans_checked_ = 0;
  // Per axis: its plan has passed its peak velocity, and only the arrival bounds apply.
  std::array<bool, 3> arriving_{};
  Vec3 velocity_ = Vec3::Zero();      // of the command, m/s, cell frame
  Vec3 acceleration_ = Vec3::Zero();  // m/s²
};

}  // namespace workcell::planning
