#pragma once
// One operating cycle of a cell under its control scheme (appendix J, eqs. 1–25): the interception,
// the approach, the synchronisation up to the downstream limit and the return, with the idle time
// of an over-sized cell, the optimal camera–robot distance D* and the verdict.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "workcell/design/cell.hpp"
#include "workcell/design/intercept.hpp"

namespace workcell::design {

// Times from the detection (s), positions in the cell frame (m).
struct CycleTiming {
  double analysis_time = 0.0;          // t_im: the analysis result is ready
  double activation_time = 0.0;        // the controller acts on it (its next sample)
  Vec3 start_position = Vec3::Zero();  // where the interception starts from
  double hold_time = 0.0;              // held there: the part could only be met upstream of the envelope
  double departure_time = 0.0;         // the effector leaves start_position (activation + hold + τd)
  double intercept_time = 0.0;         // t_m: departure to interception
  double free_interception_x = 0.0;    // where it would meet the part without holding
  double interception_x = 0.0;
  double intercept_distance = 0.0;    // d_m: interception_x from the camera
  double approach_time = 0.0;         // t_ap (16)
  double arrival_time = 0.0;          // t_arr = t_m + t_ap (16)
  double synchronisation_time = 0.0;  // t_oy: interception to the downstream limit (6)
  double productive_time = 0.0;       // t_w = t_oy − t_ap (22)
  double idle_time = 0.0;             // t_id = (L1 − d_m,free)/V_c when over-sized (25), else 0
  double return_time = 0.0;           // downstream limit back to the rest position
  double cycle_time = 0.0;            // detection to back at rest
  // When the rest position must be free for the next part: the activation (schemes 1, 3) or the
  // detection (scheme 2, which leaves for the waiting position then).
  double busy_from = 0.0;
};

// The cycle's values over D (lengths) and D/V_c (times), as the paper plots them.
struct Normalised {
  double mu = 0, r_im = 0, r_yom = 0, r_zom = 0, r_m = 0, r_dm = 0, r_1 = 0, r_0 = 0, r_ap = 0, r_arr = 0, r_w = 0,
         r_id = 0;
};

struct Cycle {
  std::optional<CycleTiming> timing;  // empty: the cell has no solution
  InterceptRoot root;                 // appendix D, for the interception as first planned
  std::string violated;               // the condition that fails, when timing is empty
};
Cycle cycle(const Cell& cell);
Normalised normalise(const Cell& cell, const CycleTiming& timing, const InterceptRoot& root);

// D* (r_1 = r_dm): the camera–robot distance at which the free interception falls on the upstream
// limit, so the cell has no idle time and the most productive time. Empty when no D in
// (0, 1000 m] has it.
std::optional<double> optimal_distance(const Cell& cell);

enum class Verdict { under_sized, optimal, over_sized, infeasible };
const char* to_string(Verdict verdict);

struct Design {
  Cell cell;
  Cycle cycle;
  std::optional<Normalised> normalised;
  std::optional<double> optimal_distance;
  std::optional<CycleTiming> optimal_timing;  // the cycle at D*
  Verdict verdict = Verdict::infeasible;
};
Design evaluate(const Cell& cell);

// The robot's x against time over the cycle (model timeline), and the part's.
std::vector<std::pair<double, double>> robot_path(const Cell& cell, const CycleTiming& timing);
std::vector<std::pair<double, double>> part_path(const Cell& cell, const CycleTiming& timing);

}  // namespace workcell::design
