#pragma once
// `workcell experiment thesis-I`: the quasi-static experiment of appendix I.6. A rectangular part lies
// at a known pose under the wrist camera, which is turned to the part's orientation and aimed at its
// calibrating position M; the part is then shifted (Δx = Δy = ±2, ±4, ±6 mm in the workpiece frame)
// or turned (0, ±2, ±4, ±6°), and the drift measured from the secondary image (I.5) is printed beside
// Tables I.1 and I.2, over three trials.
#include <cstdint>

#include "workcell/experiment/experiment.hpp"
#include "workcell/vision/wrist_camera.hpp"

namespace workcell::experiment {

struct ThesisIOptions {
  vision::WristCameraConfig camera;  // the MicronEye's 128 × 256 pixels, 128 × 64 mm on the part
  int trials = 3;                    // each lays the part at its own seeded pose
  std::uint64_t seed = 1;
};

Experiment run_thesis_i(const ThesisIOptions& options = {});

}  // namespace workcell::experiment
