// workcell tune SCENARIO [--method zn-cycle|trial-error] [--set key=value]... [--json]
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/tuning/tuning.hpp"

namespace workcell::cli {

namespace {

struct TuneOptions {
  std::string scenario;
  std::string method = "zn-cycle";
  std::vector<std::string> overrides;
  bool json = false;
};

nlohmann::ordered_json gains_json(const feedback::PidGains& g, bool with_td) {
  nlohmann::ordered_json j = {{"kc", g.kc}, {"ti_s", std::isfinite(g.ti) ? nlohmann::ordered_json(g.ti) : nullptr}};
  if (with_td) j["td_s"] = g.td;
  return j;
}

std::string ti_text(double ti) { return std::isfinite(ti) ? fmt::format("{:.3f} s", ti) : "inf"; }

void run_tune(const TuneOptions& o) {
  const auto scenario = sim::load_scenario(o.scenario, o.overrides);
  if (o.method == "zn-cycle") {
    const auto r = tuning::tune_continuous_cycle(scenario);
    if (o.json) {
      nlohmann::ordered_json j = {{"method", "zn-cycle"},
                                  {"ku", r.ku},
                                  {"pu_s", r.pu},
                                  {"pi", gains_json(r.pi, false)},
                                  {"pid", gains_json(r.pid, true)},
                                  {"trials", r.trials.size()}};
      fmt::print("{}\n", j.dump(2));
      return;
    }
    fmt::print("{}: continuous cycling (Ziegler-Nichols), {} simulated runs\n", scenario.name, r.trials.size());
    fmt::print("  ultimate gain Ku = {:.3f}, ultimate period Pu = {:.3f} s   (thesis: 1.25, 0.4 s)\n", r.ku, r.pu);
    fmt::print("  PI  (5.9):  Kc = {:.3f}, Ti = {}\n", r.pi.kc, ti_text(r.pi.ti));
    fmt::print("  PID (5.10): Kc = {:.3f}, Ti = {}, Td = {:.3f} s\n", r.pid.kc, ti_text(r.pid.ti), r.pid.td);
    return;
  }
  const auto r = tuning::tune_trial_and_error(scenario);
  if (o.json) {
    nlohmann::ordered_json j = {{"method", "trial-error"},
                                {"oscillating_kc", r.oscillating_kc},
                                {"chosen", gains_json(r.chosen, true)},
                                {"trials", r.trials.size()}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("{}: trial and error (5.3.1), {} simulated runs\n", scenario.name, r.trials.size());
  fmt::print("  oscillates from Kc = {:.3f}; chosen Kc = {:.3f}, Ti = {}, Td = {:.3f} s\n", r.oscillating_kc,
             r.chosen.kc, ti_text(r.chosen.ti), r.chosen.td);
}

}  // namespace

void register_tune_command(CLI::App& app) {
  auto opts = std::make_shared<TuneOptions>();
  auto* cmd = app.add_subcommand("tune", "Tune the overall feedback loop's PID in simulation (thesis 5.3.1)");
  cmd->add_option("scenario", opts->scenario, "Scenario file (TOML) with a PUMA arm")->required();
  cmd->add_option("--method", opts->method, "zn-cycle (Ziegler-Nichols continuous cycling) or trial-error")
      ->check(CLI::IsMember({"zn-cycle", "trial-error"}));
  add_overrides_option(cmd, opts->overrides);
  cmd->add_flag("--json", opts->json, "Print the result as JSON");
  cmd->callback([opts] { run_tune(*opts); });
}

}  // namespace workcell::cli
