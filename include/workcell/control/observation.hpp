#pragma once
// What the vision task tells the rest of the controller about a part: plain data (no heap), so it
// can cross threads and processes as it is.
#include <cstdint>
#include <optional>

#include "workcell/geometry/vector.hpp"
#include "workcell/plant/ports.hpp"
#include "workcell/vision/analysis.hpp"

namespace workcell::control {

struct Observation {
  static constexpr int kMaxFrames = 64;  // 2.9 m of part at l_f = 46 mm
  Vec3 position = Vec3::Zero();  // the effector's target on the part at capture: centroid x, y and Z_d (cell frame, m)
  std::int64_t belt_counts = 0;  // belt encoder reading when the first frame was taken
  double capture_time = 0.0;     // s
  double theta = 0.0;            // rad, orientation on the belt
  double symmetry = 0.0;         // rad, orientation is reported modulo this (0: none)
  plant::PartName identity;      // part name from the library, or "unknown"
  double confidence = 1.0;       // 0..1
  int frames = 1;                // camera frames the image was assembled from
};

// Progress of the vision task for the current part, published as it happens: the detection, each
// frame taken, and the end (analysed or refused).
struct VisionReport {
  enum class Stage { detected, acquired, analysed, refused };
  Stage stage = Stage::detected;
  double detect_time = 0.0;  // s, when the detector fired
  int frames_taken = 0;
  int frames_needed = 0;                   // frames the part needs, known once the first is taken
  std::optional<Observation> observation;  // Stage::analysed
  vision::RefusalReason refusal = vision::RefusalReason::no_part;  // Stage::refused
};

}  // namespace workcell::control
