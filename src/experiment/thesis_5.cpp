#include "workcell/experiment/thesis_5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "workcell/planning/registry.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"
#include "workcell/tuning/tuning.hpp"

namespace workcell::experiment {

namespace {

struct Case {
  std::string name;                            // as the table and the figures show it
  std::string figure;                          // the thesis's figure
  std::string thesis;                          // what the thesis reports
  std::function<void(sim::Scenario&)> change;  // from the cell as it is
};

// The true x error over synchronisation, from its start.
struct Response {
  std::vector<double> time, error_mm;
  double offset = 0, ripple = 0, max = 0, settling = 0;
  bool settled = true;  // false: the error was still outside the band at the last sample
};

Response response_of(const sim::RunResult& run) {
  Response r;
  const auto c = run.trace.column("sync_error_x_mm");
  const double start = run.summary.sync_start_time.value_or(0.0);
  for (const auto& row : run.trace.rows) {
    if (std::string_view(row.phase) != "synchronise" || row.time < start) continue;
    r.time.push_back(row.time - start);
    r.error_mm.push_back(row.values[c]);
  }
  if (run.summary.sync_error) {
    const auto& e = *run.summary.sync_error;
    r.offset = e.mean * 1e3;
    r.ripple = e.peak_to_peak * 1e3;
    r.max = e.max * 1e3;
  }
  // Settled once the error stays within 0.5 mm of the steady offset.
  r.settling = 0;
  for (std::size_t i = r.error_mm.size(); i-- > 0;)
    if (std::abs(r.error_mm[i] - r.offset) > 0.5) {
      r.settling = r.time[i];
      r.settled = i + 1 < r.error_mm.size();
      break;
    }
  return r;
}

// The last time outside the band; "never settled" when that is the last sample.
Cell settling_cell(const Response& r) {
  auto c = number(r.settling, 2);
  if (!r.settled) c.shown = "never settled";
  return c;
}

std::string gains_text(const feedback::PidGains& g) {
  return fmt::format("Kc {:.3f}, Ti {}, Td {:.3f} s", g.kc, std::isfinite(g.ti) ? fmt::format("{:.3f} s", g.ti) : "inf",
                     g.td);
}

std::function<void(sim::Scenario&)> with_gains(const feedback::PidGains& g) {
  return [g](sim::Scenario& s) { s.controller.feedback->gains = g; };
}

}  // namespace

Experiment run_thesis_5(const Thesis5Options& options) {
  const auto cell = options.cell.empty() ? shipped_scenario("thesis-cell-feedback") : options.cell;
  Experiment ex;
  ex.id = "thesis-5";
  ex.title = "Thesis chapter 5: the overall position feedback";
  ex.notes = {fmt::format("Cell: {} with its error sources on (real τd 70 ms against 67.3 ms assumed, 0.2 % scale "
                          "error, 1 % belt regulation, ALTER quantum, nominal kinematic model, joint counters).",
                          cell_label(cell)),
              "Errors are the true effector x − part x over synchronisation, after a 1.5 s settling time; offset is "
              "the mean, ripple the peak-to-peak; settling is when the error stays within 0.5 mm of the offset.",
              "The Ziegler–Nichols settings use the Ku and Pu this simulated loop has, found by `workcell tune`."};

  Table tuning_table{
      "5-tuning",
      "Ultimate gain and period (continuous cycling, 5.3.1)",
      {"v_c (mm/s)", "thesis Ku", "Ku here", "thesis Pu (s)", "Pu here (s)", "ZN PI here", "ZN PID here"},
      {},
      "The thesis tuned on its cell at one speed; here the loop is tuned at each speed."};
  Table table{
      "5-responses",
      "Synchronisation with and without the outer loop (figs. 5.1, 5.3–5.7)",
      {"case", "figure", "v_c (mm/s)", "thesis", "offset (mm)", "ripple p-p (mm)", "max |e| (mm)", "settling (s)"},
      {},
      "RT: the reduced-torque model with s = 10 mm; every other case the minimum-time model."};

  for (double vc : options.belt_speeds) {
    auto base = sim::load_scenario(cell);
    add_inputs(ex.inputs, cell, base.inputs);
    base.plant.conveyor.nominal_speed = vc * 1e-3;
    const auto zn = tuning::tune_continuous_cycle(base);
    tuning_table.rows.push_back({number(vc, 0), number(1.25, 2), number(zn.ku, 3), number(0.4, 2), number(zn.pu, 3),
                                 text(gains_text(zn.pi)), text(gains_text(zn.pid))});
    const auto reduced_torque = [](sim::Scenario& s) {
      s.controller.feedback->gains = {0.6, 0.4, 0.0};
      s.controller.path.model = planning::find_path_model("reduced-torque");
      s.controller.path.settings.lead = 10e-3;
    };
    const std::vector<Case> cases = {
        {"no feedback", "5.1", "the error accumulates", [](sim::Scenario& s) { s.controller.feedback.reset(); }},
        {"P, Kc = 0.5", "5.3a", "grows to 5.5 mm at 15 s", with_gains({0.5, INFINITY, 0.0})},
        {"P, Kc = 1.0", "5.3b", "at most 3.5 mm", with_gains({1.0, INFINITY, 0.0})},
        {"P, Kc = 1.25", "5.3c", "oscillates, growing, period 0.4 s", with_gains({1.25, INFINITY, 0.0})},
        {"PI, Ziegler–Nichols", "5.4", "±1.0 mm around +0.5 mm, settles in 1.5 s", with_gains(zn.pi)},
        {"PID, Ziegler–Nichols", "5.5", "offset about 0, settles in 0.75 s, more ripple", with_gains(zn.pid)},
        {"PI, Kc = 0.6, Ti = 0.4 s", "5.6", "±0.5 mm around 0.2 mm", with_gains({0.6, 0.4, 0.0})},
        {"PI, Kc = 0.6, Ti = 0.4 s, RT", "5.7", "10 mm offset down to 1 mm within 6 s", reduced_torque},
    };

    std::vector<report::Series> series;
    for (const auto& c : cases) {
      auto scenario = base;
      c.change(scenario);
      const auto run = sim::simulate(scenario);
      const auto r = response_of(run);
      table.rows.push_back({text(c.name), text(c.figure), number(vc, 0), text(c.thesis), number(r.offset, 2),
                            number(r.ripple, 2), number(r.max, 2), settling_cell(r)});
      series.push_back({c.name, r.time, r.error_mm, "lines"});
    }
    // Figures like the thesis's: open loop and P; ZN PI and PID; the fine-tuned PI, MT and RT.
    const std::vector<std::pair<std::string, std::vector<std::size_t>>> groups = {
        {"figs. 5.1, 5.3: no feedback and P control", {0, 1, 2, 3}},
        {"figs. 5.4, 5.5: Ziegler–Nichols PI and PID", {4, 5}},
        {"figs. 5.6, 5.7: PI Kc = 0.6, Ti = 0.4 s, MT and RT", {6, 7}}};
    for (const auto& [title, members] : groups) {
      report::Figure f{fmt::format("{}, v_c = {:.0f} mm/s", title, vc),
                       "time from synchronisation start (s)",
                       "effector x − part x (mm)",
                       {},
                       {{0.0, ""}}};
      for (std::size_t i : members) f.series.push_back(series[i]);
      ex.figures.push_back(std::move(f));
    }
  }
  ex.tables = {std::move(tuning_table), std::move(table)};
  return ex;
}

}  // namespace workcell::experiment
