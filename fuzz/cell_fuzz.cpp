// libFuzzer target for the design cell reader (scripts/fuzz cell). Any text must be refused with
// config::Error (every problem with file, line and key) or give a cell whose analysis runs: no
// crash, no other exception, no undefined behaviour (ASan, UBSan).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "source_tree_data.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/design/analysis.hpp"
#include "workcell/design/cell.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto cell = workcell::design::parse_cell(text, "fuzz.toml");
    (void)workcell::design::evaluate(cell);
  } catch (const workcell::config::Error&) {
    // Refused, as it should be.
  }
  return 0;
}
