#pragma once
// Why a cycle was refused, aborted or faulted, as a code with its numbers: the periodic path
// carries this, and describe() makes the text at the edge (summary, log, CLI).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "workcell/planning/refusal.hpp"
#include "workcell/plant/ports.hpp"
#include "workcell/vision/analysis.hpp"

namespace workcell::control {

struct Reason {
  enum class Code : std::uint8_t;
  explicit Reason(Code c) : code(c) {}

  enum class Code : std::uint8_t {
    path,                     // the path model found no path (see `path`)
    beyond_downstream_limit,  // values: x_meet, downstream limit (m)
    vision,                   // the vision analysis refused the part (see `vision`)
    command_not_finite,       // the path task produced a non-finite increment: not sent
    command_overflow,         // the increment does not fit the port's counters: not sent
    robot_refused_increment,  // see `alter`
    robot_fault,              // the robot stopped on its own
    belt_reversed,            // values: the measured belt speed (m/s, < 0), the time (s)
  };
  Code code;
  planning::Refusal path;
  vision::RefusalReason vision = vision::RefusalReason::no_part;
  plant::AlterReply alter;
  std::array<double, 2> values{};
};

// The text of a reason; `plant_detail` is what the plant's side says for vision refusals and
// robot faults (the analysis's words, the robot's fault text).
std::string describe(const Reason& reason, std::string_view plant_detail = {});

}  // namespace workcell::control
