#pragma once
// The "minimum time" discrete control model (thesis 4.3.1): a straight-line interception at
// constant speed V_r aimed at where the part will be when the robot gets there, then
// synchronisation that leads the part by the controller's delay (4.10–4.12).
#include <optional>

#include "workcell/planning/path_model.hpp"
#include "workcell/planning/refusal.hpp"

namespace workcell::planning {

// Solution of the interception equation (4.5)–(4.8): the time T = m[k]·τs after which a robot
// moving at V_r meets a part now at relative position C (C1 along the belt) moving at v_c along x.
struct InterceptSolution {
  std::optional<double> time;      // T, s; empty when no real, positive root exists
  std::optional<Refusal> refusal;  // why not (appendix D)
  double speed_ratio = 0.0;        // r = V_r / v_c (appendix D)
  double g = 0.0;                  // 1 + (r² − 1)·f of (D.3); a real root needs g ≥ 0 when r < 1
};
InterceptSolution solve_intercept(const Vec3& c, double belt_speed, double robot_speed);

struct MinimumTimeConfig {
  double robot_speed = 0.2;  // V_r, m/s
  ControllerTiming timing;
};

class MinimumTimeModel final : public PathModel {
 public:
  explicit MinimumTimeModel(const MinimumTimeConfig& config) : config_(config) {}
  std::string_view name() const override { return "minimum-time"; }
  void reset() override { synchronising_ = false; }
  PathStep step(const PathInput& in) override;
  std::vector<std::pair<std::string, double>> parameters() const override;

  // r[k] of the synchronisation phase (4.12), shared with the reduced-torque model.
  static Vec3 synchronise(const PathInput& in, const ControllerTiming& timing);

 private:
  MinimumTimeConfig config_;
  bool synchronising_ = false;
};

}  // namespace workcell::planning
