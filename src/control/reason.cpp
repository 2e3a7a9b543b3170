#include "workcell/control/reason.hpp"

#include <fmt/format.h>

namespace workcell::control {

std::string describe(const Reason& r, std::string_view plant_detail) {
  switch (r.code) {
    case Reason::Code::path: return planning::describe(r.path);
    case Reason::Code::beyond_downstream_limit:
      return fmt::format(
          "the interception point x = {:.1f} mm lies beyond the downstream limit of the envelope ({:.1f} mm)",
          r.values[0] * 1e3, r.values[1] * 1e3);
    case Reason::Code::vision:
      return fmt::format("vision: {}", plant_detail.empty() ? vision::to_string(r.vision) : plant_detail);
    case Reason::Code::command_not_finite: return "non-finite increment from the path task: not sent, the robot holds";
    case Reason::Code::command_overflow: return "increment does not fit the port's counters: not sent";
    case Reason::Code::robot_refused_increment:
      return fmt::format("robot refused the increment: {}", plant::describe(r.alter));
    case Reason::Code::robot_fault: return fmt::format("robot: {}", plant_detail.empty() ? "fault" : plant_detail);
    case Reason::Code::belt_reversed:
      return fmt::format("the belt ran backwards ({:.1f} mm/s measured at t = {:.3f} s): the part's path is no longer "
                         "the one planned, so the robot stopped following it and went back",
                         r.values[0] * 1e3, r.values[1]);
  }
  return "unknown reason";
}

}  // namespace workcell::control
