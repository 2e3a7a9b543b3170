#pragma once
// The stream of parts a line's conveyor carries past its camera (docs/line.md): parts at a fixed
// spacing, random (Poisson) arrivals with a minimum gap, or an explicit list; each part's type drawn
// from given shares (names the parts library does not know included: vision rejects them), its
// lateral position and orientation uniform within given ranges. Seeded, with its own deviates
// (cell::Normal's uniform over mt19937_64), so a seed gives the same stream with any standard library.
#include <cstdint>
#include <string>
#include <vector>

namespace workcell::line {

struct PartType {
  std::string name;    // in the parts library, or not (rejected by vision)
  double share = 1.0;  // relative: the shares need not add up to 1
};

// One part of the stream: when its leading edge reaches the camera station's detector.
struct StreamPart {
  int id = 0;  // 1, 2, ... in arrival order
  std::string type;
  double arrival = 0.0;  // s
  double lateral = 0.0;  // m, across the belt from its centreline (the cell's Y_c)
  double theta = 0.0;    // rad
};

struct StreamConfig {
  enum class Kind { fixed, poisson, list };
  Kind kind = Kind::fixed;
  int parts = 10;              // fixed and poisson
  double first_arrival = 1.0;  // s
  double spacing = 1.6;        // m between parts (fixed)
  double rate = 0.05;          // mean arrivals per s (poisson)
  double min_gap = 0.2;        // m, poisson: no two parts closer than this
  std::vector<PartType> types;
  double lateral_lo = 0.0, lateral_hi = 0.0;  // m
  double theta_lo = 0.0, theta_hi = 0.0;      // rad
  std::uint64_t seed = 1;
  std::vector<StreamPart> list;  // Kind::list: as given (ids and order are set by arrival)
};

// The stream on a belt moving at `belt_speed` (m/s), sorted by arrival. Poisson gaps are the
// minimum gap plus an exponential deviate whose mean keeps the mean rate (rate·min_gap/v < 1 is
// the reader's to check).
std::vector<StreamPart> generate_stream(const StreamConfig& config, double belt_speed);

}  // namespace workcell::line
