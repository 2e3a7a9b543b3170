#pragma once
// The workpiece riding on the belt, and the detector at the camera station that announces it.
#include <optional>
#include <string>

#include "workcell/geometry/vector.hpp"

namespace workcell::cell {

struct WorkpieceConfig {
  double start_x = -1.0;         // m, cell-frame x of the centroid at t = 0 (upstream of the detector)
  double lateral = 0.0;          // m, Y_c: centroid offset from the belt centreline (cell +y)
  double height = 0.0;           // m, Z_d: height of the effector's target above the belt surface
  double theta = 0.0;            // rad, orientation on the belt
  double length = 0.1;           // m, extent along the belt (sets the number of camera frames)
  double width = 0.05;           // m, extent across the belt
  double leading_extent = 0.05;  // m, from the centroid to the part's most downstream point
  std::string part;              // name in the parts library (what the camera sees), "" for a plain box
};

// A part fixed to the belt: its cell-frame position follows the belt's travel exactly
// (no slip; drift relative to the belt is appendix I's subject).
class Workpiece {
 public:
  Workpiece(const WorkpieceConfig& config, double belt_centreline_y, double belt_surface_z)
      : config_(config), y_(belt_centreline_y + config.lateral), z_(belt_surface_z + config.height) {}
  Vec3 target(double belt_position) const { return {config_.start_x + belt_position, y_, z_}; }
  double leading_edge_x(double belt_position) const { return config_.start_x + belt_position + config_.leading_extent; }
  const WorkpieceConfig& config() const { return config_; }

 private:
  WorkpieceConfig config_;
  double y_, z_;
};

// A light barrier across the belt: fires once when the part's leading edge reaches it.
class Detector {
 public:
  explicit Detector(double x) : x_(x) {}
  struct Event {
    double time;           // s
    double belt_position;  // m, true belt travel at the event
  };
  // Returns the event on the step in which the leading edge crosses the barrier.
  std::optional<Event> update(double time, double leading_edge_x, double belt_position) {
    if (fired_ || leading_edge_x < x_) return std::nullopt;
    fired_ = true;
    return Event{time, belt_position};
  }
  double x() const { return x_; }

 private:
  double x_;
  bool fired_ = false;
};

}  // namespace workcell::cell
