#pragma once
// The controller's side of the ALTER port. It keeps the exact accumulated command the path task
// wants and sends, every sample, the change of its rounded value (docs/errata.md item 8), so integer
// truncation never accumulates. It is also the last guard before the robot: a non-finite increment
// is never sent (the robot holds), and an increment over the port's limit is clipped, the rest
// carried to the next samples. The effector's rotation about the base z goes the same way, in the
// port's rotation quantum and within its own limit.
#include <array>
#include <cstdint>
#include <optional>

#include "workcell/control/reason.hpp"
#include "workcell/geometry/vector.hpp"
#include "workcell/plant/ports.hpp"

namespace workcell::control {

class CommandStreamer {
 public:
  CommandStreamer(plant::RobotPort& port, const Vec3& start);

  struct Result {
    bool sent = false;              // an increment (possibly zero) reached the robot
    bool clipped = false;           // limited to the port's maximum increment
    std::optional<Reason> problem;  // why nothing (or less) was sent
  };
  // `rotation`: the change of the effector's rotation, rad.
  Result send(const Vec3& increment, double rotation = 0.0);

  const Vec3& desired() const { return desired_; }               // start + Σ r: the path task's p_r
  Vec3 commanded() const;                                        // what the robot was told: start + counts·quantum
  double desired_rotation() const { return desired_rotation_; }  // rad from the start's
  double commanded_rotation() const;                             // rad: counts·rotation quantum
  std::int64_t clipped_samples() const { return clipped_samples_; }

 private:
  plant::RobotPort& port_;
  Vec3 start_;
  Vec3 desired_;
  double desired_rotation_ = 0.0;
  std::array<std::int64_t, 3> sent_{0, 0, 0};
  std::int64_t sent_rotation_ = 0;
  std::int64_t clipped_samples_ = 0;
};

}  // namespace workcell::control
