#pragma once
// Chapter 5 rerun in simulation: the error of the open-loop cell (fig. 5.1), P control with
// Kc = 0.5, 1.0, 1.25 (fig. 5.3), the Ziegler–Nichols PI and PID (figs. 5.4, 5.5, with this loop's
// own Ku and Pu), and the fine-tuned PI Kc = 0.6, Ti = 0.4 s for MT and RT (figs. 5.6, 5.7), each
// with its steady offset, ripple and settling time beside the thesis's.
#include <filesystem>
#include <vector>

#include "workcell/experiment/experiment.hpp"

namespace workcell::experiment {

struct Thesis5Options {
  std::filesystem::path cell;                    // default: scenarios/thesis-cell-feedback.toml
  std::vector<double> belt_speeds = {100, 150};  // mm/s
};

Experiment run_thesis_5(const Thesis5Options& options = {});

}  // namespace workcell::experiment
