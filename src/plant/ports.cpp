#include "workcell/plant/ports.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "workcell/geometry/units.hpp"

namespace workcell::plant {

std::string describe(const AlterReply& reply) {
  switch (reply.refusal) {
    case AlterReply::Refusal::none: return "accepted";
    case AlterReply::Refusal::no_sample_open: return "no sample open";
    case AlterReply::Refusal::over_speed_limit:
      return fmt::format("increment of {:.3f} mm exceeds the limit of {:.3f} mm per sample", reply.increment / 1e-3,
                         reply.limit / 1e-3);
    case AlterReply::Refusal::over_rotation_limit:
      return fmt::format("rotation of {:.3f} deg exceeds the limit of {:.3f} deg per sample",
                         units::to_deg(reply.increment), units::to_deg(reply.limit));
  }
  return "unknown";
}

PartName PartName::of(std::string_view name) {
  PartName out;
  // Longer names are cut: the library's names are short, and the code only has to tell parts apart.
  const auto n = std::min(name.size(), out.chars.size() - 1);
  std::copy_n(name.begin(), n, out.chars.begin());
  return out;
}

std::string_view PartName::view() const { return {chars.data()}; }

}  // namespace workcell::plant
