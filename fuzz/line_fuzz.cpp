// libFuzzer target for the line scenario reader (scripts/fuzz line). Any text must either be
// refused with config::Error (every problem with file, line and key) or give a line whose every
// robot's cycle, placed on the line for a part of its cell's type, validates: no crash, no other
// exception, no undefined behaviour (ASan, UBSan). The cell files it names are the shipped
// scenarios (the input is read as if it were scenarios/fuzz.toml).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "source_tree_data.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/line/line_scenario.hpp"
#include "workcell/line/line_simulation.hpp"
#include "workcell/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto line = workcell::line::parse_line_scenario(text, WORKCELL_SOURCE_DIR "/scenarios/fuzz.toml");
    for (const auto& robot : line.robots) {
      const workcell::line::StreamPart part{1, robot.cell.plant.workpiece.part, 0.0, 0.0, 0.0};
      if (!workcell::sim::validate(workcell::line::place_cycle(line, robot, part).scenario).empty()) __builtin_trap();
    }
  } catch (const workcell::config::Error&) {
    // Refused, as it should be.
  }
  return 0;
}
