#include "workcell/report/run_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "workcell/report/html.hpp"

namespace workcell::report {

namespace {

// Flattens a JSON object into dotted-key rows.
void flatten(const nlohmann::ordered_json& j, const std::string& prefix, std::vector<std::vector<std::string>>& rows) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, key, rows);
    } else if (it->is_number_float()) {
      rows.push_back({key, fmt::format("{:.3f}", it->get<double>())});
    } else if (it->is_string()) {
      rows.push_back({key, it->get<std::string>()});
    } else {
      rows.push_back({key, it->dump()});
    }
  }
}

// A trace column against time; rows before `from` (s) are left out.
Series column_series(const sim::Trace& trace, std::string_view column, std::string title,
                     double from = -std::numeric_limits<double>::infinity()) {
  Series s{std::move(title), {}, {}, "lines"};
  const auto c = trace.column(column);
  for (const auto& r : trace.rows) {
    if (r.time < from) continue;
    s.x.push_back(r.time);
    s.y.push_back(r.values[c]);
  }
  return s;
}

std::vector<std::vector<std::string>> scenario_rows(const sim::Scenario& scenario) {
  const auto& s = scenario.plant;
  const auto& c = scenario.controller;
  auto mm = [](double m) { return fmt::format("{:.1f} mm", m * 1e3); };
  auto mm_s = [](double m) { return fmt::format("{:.1f} mm/s", m * 1e3); };
  auto ms = [](double sec) { return fmt::format("{:.1f} ms", sec * 1e3); };
  return {
      {"scenario", scenario.name},
      {"source", scenario.source},
      {"conveyor speed v_c", mm_s(s.conveyor.nominal_speed)},
      {"regulation error (1σ)", fmt::format("{:.2f} %", s.conveyor.regulation_error * 100)},
      {"belt encoder resolution", fmt::format("{:.3f} mm/count", s.encoder_resolution * 1e3)},
      {"camera station x", mm(s.camera.station_x)},
      {"workpiece Y_c, Z_d", fmt::format("{:.1f} mm, {:.1f} mm", s.workpiece.lateral * 1e3, s.workpiece.height * 1e3)},
      {"robot home (x0, y0, z0)", fmt::format("({:.1f}, {:.1f}, {:.1f}) mm", c.cycle.home.x() * 1e3,
                                              c.cycle.home.y() * 1e3, c.cycle.home.z() * 1e3)},
      {"path model", std::string(c.path.model->name)},
      {"robot speed V_r", mm_s(c.path.settings.robot_speed)},
      {"controller delays", c.path.delays == control::PathConfig::Delays::compensated ? "compensated" : "ignored"},
      {"controller τs, τd, τa",
       fmt::format("{}, {}, {}", ms(c.timing.sample_period), ms(c.timing.preparatory_delay), ms(c.timing.total_delay))},
      {"plant τd", ms(s.motion_controller.preparatory_delay)},
      {"ALTER quantum", fmt::format("{:.4f} mm", s.motion_controller.quantum * 1e3)},
      {"envelope", fmt::format("{} to {}", mm(c.cycle.envelope.upstream_limit), mm(c.cycle.envelope.downstream_limit))},
  };
}

}  // namespace

std::string run_report_html(const sim::RunResult& run, const nlohmann::ordered_json& summary) {
  const auto& s = run.scenario;
  HtmlPage page(fmt::format("workcell run: {}", s.name));
  if (!s.description.empty()) page.paragraph(s.description);
  page.heading("Parameters");
  page.table({"parameter", "value"}, scenario_rows(s));
  page.heading("Summary");
  std::vector<std::vector<std::string>> rows;
  flatten(summary, "", rows);
  page.table({"key", "value"}, rows);

  page.heading("Effector and workpiece along the conveyor (cf. fig. 4.14a)");
  Figure x{"x position against time", "time (s)", "x (mm)", {}, {}};
  x.series.push_back(column_series(run.trace, "workpiece_x_mm", "workpiece"));
  x.series.push_back(column_series(run.trace, "effector_x_mm", "effector"));
  x.series.push_back(column_series(run.trace, "command_x_mm", "command p_r"));
  const auto& envelope = s.controller.cycle.envelope;
  x.markers = {{envelope.upstream_limit * 1e3, "upstream limit"},
               {envelope.downstream_limit * 1e3, "downstream limit"},
               {s.plant.camera.station_x * 1e3, "camera station"}};
  page.figure(x);

  if (run.summary.sync_start_time) {
    page.heading("Synchronisation error (cf. figs. 4.18, 4.20)");
    Figure e{"effector x − workpiece x from the start of synchronisation", "time (s)", "error (mm)", {}, {}};
    auto err = column_series(run.trace, "sync_error_x_mm", "x error", *run.summary.sync_start_time);
    // Only while synchronising: the return home is not an error.
    if (run.summary.sync_end_time)
      while (!err.x.empty() && err.x.back() > *run.summary.sync_end_time) {
        err.x.pop_back();
        err.y.pop_back();
      }
    e.series.push_back(std::move(err));
    e.markers = {{0.0, ""}};
    page.figure(e);
  }

  page.heading("Lateral and vertical motion");
  Figure yz{"y and z against time", "time (s)", "position (mm)", {}, {}};
  yz.series.push_back(column_series(run.trace, "effector_y_mm", "effector y"));
  yz.series.push_back(column_series(run.trace, "workpiece_y_mm", "workpiece y"));
  yz.series.push_back(column_series(run.trace, "effector_z_mm", "effector z"));
  yz.series.push_back(column_series(run.trace, "workpiece_z_mm", "workpiece z"));
  page.figure(yz);
  return page.str();
}

}  // namespace workcell::report
