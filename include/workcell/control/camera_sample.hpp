#pragma once
// What the vision task reads and publishes when it runs away from the sensor link (another thread
// or process, placement/): the camera port as the link thread saw it at one sensor state, and the
// task's progress after it.
#include <cstdint>
#include <optional>

#include "workcell/control/channel.hpp"
#include "workcell/control/observation.hpp"
#include "workcell/plant/ports.hpp"

namespace workcell::control {

// The camera port at one sensor state.
struct CameraSample {
  std::int64_t belt_counts = 0;
  double resolution = 0.0;                                    // m per belt count
  std::optional<plant::CameraPort::DetectorEvent> detection;  // on the state of a new detector event
  // With a new detection: the camera station's analysis of that part's frames (take_first_frame).
  std::optional<plant::FrameAnalysis> analysis;
};

// The vision task's newest report once it has processed a camera sample: the link thread knows
// from through_sample that the report answers the sample it sent last.
struct VisionProgress {
  std::optional<Stamped<VisionReport>> report;  // none before the first
  std::uint64_t through_sample = 0;             // the sequence of the camera sample processed last
};

}  // namespace workcell::control
