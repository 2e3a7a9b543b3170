#include "workcell/planning/refusal.hpp"

#include <fmt/format.h>

#include "workcell/geometry/units.hpp"

namespace workcell::planning {

std::string describe(const Refusal& r) {
  const auto& v = r.values;
  switch (r.code) {
    case Refusal::Code::robot_slower_than_belt:
      return fmt::format("no real interception time: the robot ({:.1f} mm/s) is slower than the belt ({:.1f} mm/s), "
                         "V_r/v_c = {:.3f} < 1 and g = 1 + (r²−1)·f = {:.3f} < 0 (appendix D, f = {:.3f})",
                         v[0] * 1e3, v[1] * 1e3, v[2], v[3], v[4]);
    case Refusal::Code::cannot_catch_up:
      return fmt::format(
          "no positive interception time: the part is already {:.1f} mm downstream of the robot's command "
          "and the robot ({:.1f} mm/s) cannot catch up with the belt ({:.1f} mm/s)",
          v[0] * 1e3, v[1] * 1e3, v[2] * 1e3);
    case Refusal::Code::no_elliptical_interception:
      return fmt::format("no elliptical interception: the robot ({:.1f} mm/s) cannot cover the arc before the part "
                         "({:.1f} mm/s) passes (4.29 has no root)",
                         v[0] * 1e3, v[1] * 1e3);
    case Refusal::Code::no_linearised_root:
      return "no root of the linearised interception equation (4.37) with a horizontal reach larger than the descent "
             "(the thesis's form of E needs a > b)";
    case Refusal::Code::speeds_nearly_equal:
      return fmt::format(
          "the robot's cruise speed V_r = {:.1f} mm/s is within {:.1f} % of the belt's speed v_c = {:.1f} "
          "mm/s: the linearised interception equation (4.37) degenerates (its w² coefficient is within "
          "the linearised E's error of zero) and has no reliable root; use the exact solver "
          "(path.solver = \"exact\") or a robot speed further from the belt's",
          v[0] * 1e3, v[2] * 100, v[1] * 1e3);
    case Refusal::Code::belt_not_slower_than_robot:
      return fmt::format("the belt ({:.1f} mm/s) is not slower than the robot's speed limit ({:.1f} mm/s): the robot "
                         "could not move with the part after meeting it",
                         v[1] * 1e3, v[0] * 1e3);
    case Refusal::Code::joint_limit:
      if (v[1] != 0.0)
        return fmt::format("the planned interception needs {:.1f} N·m at joint {} {:.2f} s ahead, over its torque "
                           "limit of {:.1f} N·m (the robot file's, by the inverse dynamics)",
                           v[2], static_cast<int>(v[0]), v[4], v[3]);
      return fmt::format("the planned interception turns joint {} at {:.1f} deg/s {:.2f} s ahead, over its velocity "
                         "limit of {:.1f} deg/s (the robot file's)",
                         static_cast<int>(v[0]), units::to_deg(v[2]), v[4], units::to_deg(v[3]));
    case Refusal::Code::unreachable:
      return fmt::format("the planned interception passes ({:.1f}, {:.1f}, {:.1f}) mm {:.2f} s ahead, where the arm "
                         "has no solution in its posture with the tool pointing down",
                         v[0] * 1e3, v[1] * 1e3, v[2] * 1e3, v[3]);
  }
  return "unknown path refusal";
}

}  // namespace workcell::planning
