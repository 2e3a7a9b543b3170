#pragma once
// A path model turns what the path task knows at sample k into the increment r[k] that it sends
// to the robot's ALTER port. Models: MinimumTimeModel (thesis 4.3.1); the reduced-torque model
// (4.3.2) implements the same interface.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "workcell/geometry/vector.hpp"
#include "workcell/planning/refusal.hpp"

namespace workcell::planning {

// The delays the path model assumes for the robot's motion controller (4.2). They may differ
// from the real controller's; setting them to zero gives the "delays ignored" controller of fig. 4.18.
struct ControllerTiming {
  double sample_period = 0.0288;      // τs, s
  double preparatory_delay = 0.0673;  // τd, s
  double total_delay = 0.0961;        // τa = τd + τs, s
};

// What the path task knows at sample k.
struct PathInput {
  std::int64_t k = 0;
  Vec3 part = Vec3::Zero();     // p_w[k]: the part's target point now, cell frame (from vision + belt encoder)
  double belt_speed = 0.0;      // v_c[k], measured from the belt encoder, m/s
  Vec3 command = Vec3::Zero();  // p_r[k-1]: the robot's accumulated command before this sample, cell frame
};

enum class Phase { intercept, transition, synchronise };

struct PathStep {
  Vec3 increment = Vec3::Zero();          // r[k], m
  Phase phase = Phase::intercept;         // the phase this increment belongs to
  bool interception_completed = false;    // this increment is the last of the interception
  std::optional<Refusal> refusal;         // no path exists (then increment is zero)
  double predicted_intercept_time = 0.0;  // m[k]·τs, s (interception phase only)
};

class PathModel {
 public:
  virtual ~PathModel() = default;
  virtual std::string_view name() const = 0;
  // Starts a new interception.
  virtual void reset() = 0;
  virtual PathStep step(const PathInput& in) = 0;
  // The model's parameters for the run's summary, with units in the names.
  virtual std::vector<std::pair<std::string, double>> parameters() const = 0;
};

}  // namespace workcell::planning
