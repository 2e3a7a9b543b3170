#pragma once
// Why a path model found no path, as a code with its numbers: the periodic path carries this, and
// the text is made only at the edge (summary, log, CLI) by describe().
#include <array>
#include <cstdint>
#include <string>

namespace workcell::planning {

struct Refusal {
  enum class Code : std::uint8_t {
    robot_slower_than_belt,      // appendix D: g < 0. values: V_r, v_c (m/s), r, g, f
    cannot_catch_up,             // the part is past the command. values: C1 (m), V_r, v_c (m/s)
    no_elliptical_interception,  // (4.29) has no root. values: V_r, v_c (m/s)
    no_linearised_root,          // (4.37) has no usable root
    speeds_nearly_equal,         // (4.37) degenerate, V_r/v_c near 1. values: V_r, v_c (m/s), |V_r/v_c − 1|
    belt_not_slower_than_robot,  // a speed-limited model cannot move with the part. values: V_r, v_c (m/s)
    joint_limit,  // the plan takes a joint past its limit. values: joint (1-based), 1 torque | 0 velocity, value,
                  // limit (N·m or rad/s), time into the plan (s)
    unreachable,  // the plan leaves the arm's reach in its posture. values: x, y, z (m, cell frame), time into
                  // the plan (s)
  };
  Code code = Code::robot_slower_than_belt;
  std::array<double, 5> values{};
};

std::string describe(const Refusal& refusal);

}  // namespace workcell::planning
