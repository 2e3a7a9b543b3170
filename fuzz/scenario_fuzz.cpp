// libFuzzer target for the scenario reader (scripts/fuzz scenario). Any text must either be refused
// with config::Error (every problem with file, line and key) or give a scenario that validates: no
// crash, no other exception, no undefined behaviour (ASan, UBSan), and nothing accepted that
// sim::validate() would refuse.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "source_tree_data.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto scenario = workcell::sim::parse_scenario(text, "fuzz.toml");
    if (!workcell::sim::validate(scenario).empty()) __builtin_trap();
  } catch (const workcell::config::Error&) {
    // Refused, as it should be.
  }
  return 0;
}
