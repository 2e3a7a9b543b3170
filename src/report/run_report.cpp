#include "workcell/report/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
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

bool has_column(const sim::Trace& trace, std::string_view column) {
  return std::find(trace.columns.begin(), trace.columns.end(), column) != trace.columns.end();
}

// A trace column against another (time when `x_column` is empty), over rows with time in
// [from, to]; time measured from `t0`.
Series column_series(const sim::Trace& trace, std::string_view x_column, std::string_view column, std::string title,
                     double from = -std::numeric_limits<double>::infinity(),
                     double to = std::numeric_limits<double>::infinity(), double t0 = 0.0) {
  Series s{std::move(title), {}, {}, "lines"};
  const auto c = trace.column(column);
  const auto cx = x_column.empty() ? c : trace.column(x_column);
  for (const auto& r : trace.rows) {
    if (r.time < from || r.time > to) continue;
    s.x.push_back(x_column.empty() ? r.time - t0 : r.values[cx]);
    s.y.push_back(r.values[c]);
  }
  return s;
}

Series time_series(const sim::Trace& trace, std::string_view column, std::string title) {
  return column_series(trace, "", column, std::move(title));
}

// One series per joint of `pattern` ("q{}_deg"), those the trace has.
Figure joint_figure(const sim::Trace& trace, std::string title, std::string y_label, std::string_view pattern) {
  Figure f{std::move(title), "time (s)", std::move(y_label), {}, {}};
  for (int j = 1; j <= 6; ++j) {
    const auto column = fmt::format(fmt::runtime(pattern), j);
    if (has_column(trace, column)) f.series.push_back(time_series(trace, column, fmt::format("joint {}", j)));
  }
  return f;
}

// The cycle's phases against time, as steps between the phases' rows (docs/formats.md's order).
Figure timeline_figure(const sim::Trace& trace) {
  static const std::vector<std::string> order = {"idle",        "acquire", "analyse", "wait",    "intercept",
                                                 "synchronise", "return",  "done",    "refused", "aborted"};
  Figure f{"Phases of the cycle", "time (s)", "phase", {}, {}};
  std::vector<std::string> seen;
  for (const auto& r : trace.rows)
    if (std::find(seen.begin(), seen.end(), r.phase) == seen.end()) seen.emplace_back(r.phase);
  for (const auto& p : order)
    if (std::find(seen.begin(), seen.end(), p) != seen.end()) f.y_categories.push_back(p);
  Series s{"phase", {}, {}, "lines"};
  for (const auto& r : trace.rows) {
    const auto y =
        static_cast<double>(std::find(f.y_categories.begin(), f.y_categories.end(), r.phase) - f.y_categories.begin());
    if (!s.y.empty() && s.y.back() != y) {  // a step: the old phase up to this row's time
      s.x.push_back(r.time);
      s.y.push_back(s.y.back());
    }
    s.x.push_back(r.time);
    s.y.push_back(y);
  }
  f.series.push_back(std::move(s));
  f.height = 300;
  return f;
}

std::string mm_text(std::optional<double> m) { return m ? fmt::format("{:.1f} mm", *m * 1e3) : "—"; }
std::string s_text(std::optional<double> sec) { return sec ? fmt::format("{:.3f} s", *sec) : "—"; }

// Status, synchronisation error, interception, productive space and cycle time, with what the
// thesis reports for the same path model (section 4.4.3); the experiments compare the rest.
std::vector<std::vector<std::string>> key_figures(const sim::RunResult& run) {
  const auto& sum = run.summary;
  const bool mt = sum.model == "minimum-time";
  const bool rt = sum.model == "reduced-torque";
  const auto& e = sum.sync_error;
  const std::string thesis_error = mt   ? "0 simulated, 1.0–2.5 measured (4.4.3.2)"
                                   : rt ? "1.0–2.0 with a proper V_r/v_c (4.4.3.3)"
                                        : "";
  return {
      {"status", sum.status, ""},
      {"sync error RMS", e ? fmt::format("{:.3f} mm", e->rms * 1e3) : "—", ""},
      {"sync error max |e|", e ? fmt::format("{:.3f} mm", e->max * 1e3) : "—", thesis_error},
      {"interception time", s_text(sum.interception_time), ""},
      {"productive space d_p", mm_text(sum.productive_space), ""},
      {"cycle time", s_text(sum.cycle_time), ""},
  };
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
  const auto& tr = run.trace;
  HtmlPage page(fmt::format("workcell run: {}", s.name));
  if (!s.description.empty()) page.paragraph(s.description);
  if (!run.summary.reason.empty()) page.paragraph("Why not ok: " + run.summary.reason);
  page.aside_table("Key figures", {"quantity", "this run", "thesis"}, key_figures(run));

  Figure x{"Effector and workpiece along the conveyor (cf. fig. 4.14a)", "time (s)", "x (mm)", {}, {}};
  x.series.push_back(time_series(tr, "workpiece_x_mm", "workpiece"));
  x.series.push_back(time_series(tr, "effector_x_mm", "effector"));
  x.series.push_back(time_series(tr, "command_x_mm", "command p_r"));
  const auto& envelope = s.controller.cycle.envelope;
  x.markers = {{envelope.upstream_limit * 1e3, "upstream limit", Marker::Kind::limit},
               {envelope.downstream_limit * 1e3, "downstream limit", Marker::Kind::limit},
               {s.plant.camera.station_x * 1e3, "camera station", Marker::Kind::station}};
  page.figure(x);

  if (const auto from = run.summary.sync_start_time) {
    // Only while synchronising: the return home is not an error.
    Figure e{"Synchronisation error, effector x − workpiece x (cf. figs. 4.18, 4.20)",
             "time from the start of synchronisation (s)",
             "error (mm)",
             {column_series(tr, "", "sync_error_x_mm", "x error", *from,
                            run.summary.sync_end_time.value_or(std::numeric_limits<double>::infinity()), *from)},
             {{0.0, "zero", Marker::Kind::reference},
              {s.simulation.sync_tolerance * 1e3, "+ tolerance", Marker::Kind::limit},
              {-s.simulation.sync_tolerance * 1e3, "− tolerance", Marker::Kind::limit}}};
    page.figure(e);
  }

  page.figure(timeline_figure(tr));
  for (const auto& [axis, name] : {std::pair{'y', "lateral"}, std::pair{'z', "vertical"}}) {
    Figure p{fmt::format("Path seen from {}: x–{}", axis == 'y' ? "above" : "the side", axis),
             "x (mm)",
             fmt::format("{} (mm, {})", axis, name),
             {},
             {}};
    for (const char* who : {"effector", "workpiece", "command"})
      p.series.push_back(column_series(tr, fmt::format("{}_x_mm", who), fmt::format("{}_{}_mm", who, axis), who));
    page.figure(p);
  }
  if (has_column(tr, "q1_deg")) page.figure(joint_figure(tr, "Joint angles", "q (deg)", "q{}_deg"));
  if (has_column(tr, "tau1_nm")) page.figure(joint_figure(tr, "Joint torques", "τ (N·m)", "tau{}_nm"));
  if (has_column(tr, "feedback_error_mm")) {
    Figure f{"Overall position feedback (chapter 5, docs/feedback.md)", "time (s)", "mm", {}, {{0.0, "zero"}}};
    f.series.push_back(time_series(tr, "feedback_error_mm", "error e_x = p_w − x_act"));
    f.series.push_back(time_series(tr, "feedback_output_mm", "PID output (offset added to the commands)"));
    page.figure(f);
  }

  page.begin_fold("Parameters");
  page.table({"parameter", "value"}, scenario_rows(s));
  page.end_fold();
  page.begin_fold("Summary (summary.json)");
  std::vector<std::vector<std::string>> rows;
  flatten(summary, "", rows);
  page.table({"key", "value"}, rows);
  page.end_fold();
  return page.str();
}

}  // namespace workcell::report
