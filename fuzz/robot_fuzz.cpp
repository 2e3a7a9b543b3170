// libFuzzer target for the robot file reader (scripts/fuzz robot). Any text must be refused with
// config::Error (every problem with file, line and key) or give a model whose forward kinematics at
// the zero posture are finite: no crash, no other exception, no undefined behaviour (ASan, UBSan).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "workcell/config/reader.hpp"
#include "workcell/robot/kinematics.hpp"
#include "workcell/robot/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = workcell::robot::parse_robot(text, "fuzz.toml");
    try {
      const workcell::robot::Kinematics kinematics(model);
      if (!kinematics.forward(workcell::robot::Joints::Zero()).position.allFinite()) __builtin_trap();
    } catch (const std::invalid_argument&) {
      // Not a PUMA-type arm: the kinematics say so, as they should.
    }
  } catch (const workcell::config::Error&) {
    // Refused, as it should be.
  }
  return 0;
}
