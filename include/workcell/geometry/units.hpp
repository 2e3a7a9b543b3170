#pragma once
// SI inside (m, s, rad); files, the CLI and reports speak mm, mm/s, ms and degrees.
#include <numbers>

namespace workcell::units {

constexpr double mm = 1e-3;                       // metres per millimetre
constexpr double ms = 1e-3;                       // seconds per millisecond
constexpr double deg = std::numbers::pi / 180.0;  // radians per degree

constexpr double to_mm(double metres) { return metres / mm; }
constexpr double to_ms(double seconds) { return seconds / ms; }
constexpr double to_deg(double radians) { return radians / deg; }

}  // namespace workcell::units
