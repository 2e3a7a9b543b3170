#pragma once
// The controller's side of the ALTER port. It keeps the exact accumulated command the path task
// wants and sends, every sample, the change of its rounded value (docs/errata.md item 8), so integer
// truncation never accumulates. It is also the last guard before the robot: a non-finite increment
// is never sent (the robot holds), and an increment over the port's limit is clipped, the rest
// carried to the next samples.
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
  Result send(const Vec3& increment);

  const Vec3& desired() const { return desired_; }  // start + Σ r: the path task's p_r
  Vec3 commanded() const;                           // what the robot was told: start + counts·quantum
  std::int64_t clipped_samples() const { return clipped_samples_; }

 private:
  plant::RobotPort& port_;
  Vec3 start_;
  Vec3 desired_;
  std::array<std::int64_t, 3> sent_{0, 0, 0};
  std::int64_t clipped_samples_ = 0;
};

}  // namespace workcell::control
