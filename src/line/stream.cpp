#include "workcell/line/stream.hpp"

#include <algorithm>
#include <cmath>

#include "workcell/cell/random.hpp"

namespace workcell::line {

namespace {

// A type by its share: the first whose cumulative share exceeds u·total.
const std::string& pick_type(const std::vector<PartType>& types, double u) {
  double total = 0.0;
  for (const auto& t : types) total += t.share;
  double cumulative = 0.0;
  for (const auto& t : types) {
    cumulative += t.share;
    if (u * total < cumulative) return t.name;
  }
  return types.back().name;
}

}  // namespace

std::vector<StreamPart> generate_stream(const StreamConfig& config, double belt_speed) {
  cell::Normal random(config.seed);  // its uniform deviates only
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * random.uniform_open(); };
  std::vector<StreamPart> parts;
  if (config.kind == StreamConfig::Kind::list) {
    parts = config.list;
    std::stable_sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.arrival < b.arrival; });
  } else {
    const double min_period = config.min_gap / belt_speed;
    double arrival = config.first_arrival;
    for (int i = 0; i < config.parts; ++i) {
      StreamPart p;
      p.arrival = arrival;
      p.type = config.types.empty() ? std::string() : pick_type(config.types, random.uniform_open());
      p.lateral = uniform(config.lateral_lo, config.lateral_hi);
      p.theta = uniform(config.theta_lo, config.theta_hi);
      parts.push_back(p);
      if (config.kind == StreamConfig::Kind::fixed) {
        arrival = config.first_arrival + (i + 1) * config.spacing / belt_speed;
      } else {
        const double mean_extra = 1.0 / config.rate - min_period;
        arrival += min_period - mean_extra * std::log(random.uniform_open());
      }
    }
  }
  for (std::size_t i = 0; i < parts.size(); ++i) parts[i].id = static_cast<int>(i) + 1;
  return parts;
}

}  // namespace workcell::line
