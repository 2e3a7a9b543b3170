// A program on the installed workcell libraries: the PUMA 560's forward kinematics from the shipped
// robot file, and one simulated cycle of the thesis's cell from the shipped scenario.
// Usage: consumer [DATA_DIR]   (default: the installed share/workcell)
#include <fmt/core.h>

#include <exception>

#include "workcell/config/data_directory.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/robot/kinematics.hpp"
#include "workcell/robot/model.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"

int main(int argc, char** argv) try {
  using namespace workcell;
  // A program outside the install's bin/ is told where the data directory is.
  config::set_data_directory_option(argc > 1 ? argv[1] : INSTALLED_DATA_DIR);

  const robot::Kinematics puma(robot::load_robot(robot::resolve_robot("puma560")));
  robot::Joints q;
  q << 0, 45, 180, 0, 45, 0;
  const Vec3 p = puma.forward(q * units::deg).position / units::mm;
  fmt::print("puma560 fk q_deg 0,45,180,0,45,0: position_mm {:.3f} {:.3f} {:.3f}\n", p.x(), p.y(), p.z());

  const auto scenario = config::data_directory().path / "scenarios" / "thesis-cell-100.toml";
  const sim::Summary summary = sim::simulate(sim::load_scenario(scenario)).summary;
  if (!summary.sync_error) {
    fmt::print("thesis-cell-100: {} ({}), no synchronisation\n", summary.status, summary.reason);
    return 1;
  }
  fmt::print("thesis-cell-100: {}, sync error rms {:.3f} mm, max {:.3f} mm ({} samples)\n", summary.status,
             units::to_mm(summary.sync_error->rms), units::to_mm(summary.sync_error->max), summary.sync_error->samples);
  return summary.status == "ok" ? 0 : 1;
} catch (const std::exception& e) {
  fmt::print(stderr, "consumer: {}\n", e.what());
  return 1;
}
