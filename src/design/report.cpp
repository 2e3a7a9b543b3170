#include "workcell/design/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "workcell/geometry/units.hpp"
#include "workcell/report/html.hpp"

namespace workcell::design {

using units::mm;

namespace {

constexpr Scheme schemes[] = {Scheme::home, Scheme::waiting_position, Scheme::upstream_limit};

nlohmann::json number_or_null(const std::optional<double>& v, double scale = 1.0) {
  return v && std::isfinite(*v) ? nlohmann::json(*v * scale) : nlohmann::json(nullptr);
}

nlohmann::json rate_json(const SchemeRate& r, const std::optional<double>& spacing, double belt_speed) {
  nlohmann::json j;
  j["scheme"] = static_cast<int>(r.scheme);
  if (!r.timing) {
    j["violated_condition"] = r.violated;
    return j;
  }
  j["cycle_time_s"] = r.timing->cycle_time;
  j["productive_time_s"] = r.timing->productive_time;
  j["min_period_s"] = r.min_period;
  j["min_spacing_mm"] = r.min_spacing / mm;
  j["max_parts_per_minute"] = r.max_rate;
  if (spacing) j["parts_per_minute"] = parts_per_minute(r, *spacing, belt_speed);
  return j;
}

}  // namespace

DesignReport make_report(const Cell& cell, std::optional<double> spacing) {
  DesignReport r{evaluate(cell), {}, spacing};
  for (auto s : schemes) r.rates.push_back(scheme_rate(cell, s));
  return r;
}

nlohmann::json to_json(const DesignReport& report) {
  const auto& d = report.design;
  const auto& c = d.cell;
  const auto& t = d.cycle.timing;
  const auto field = [&](double CycleTiming::*member, double scale = 1.0) {
    return t ? number_or_null((*t).*member, scale) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["name"] = c.name;
  j["scheme"] = static_cast<int>(c.scheme);
  j["distance_mm"] = c.distance() / mm;
  j["speed_ratio"] = c.robot_speed / c.belt_speed;
  j["intercept_time_s"] = field(&CycleTiming::intercept_time);
  j["intercept_distance_mm"] = field(&CycleTiming::intercept_distance, 1.0 / mm);
  j["productive_time_s"] = field(&CycleTiming::productive_time);
  j["idle_time_s"] = field(&CycleTiming::idle_time);
  j["optimal_distance_mm"] = number_or_null(d.optimal_distance, 1.0 / mm);
  j["verdict"] = to_string(d.verdict);
  j["violated_condition"] = t ? nlohmann::json(nullptr) : nlohmann::json(d.cycle.violated);
  j["optimal_productive_time_s"] =
      d.optimal_timing ? nlohmann::json(d.optimal_timing->productive_time) : nlohmann::json(nullptr);
  j["analysis_time_s"] = field(&CycleTiming::analysis_time);
  j["activation_time_s"] = field(&CycleTiming::activation_time);
  j["hold_time_s"] = field(&CycleTiming::hold_time);
  j["departure_time_s"] = field(&CycleTiming::departure_time);
  j["interception_x_mm"] = field(&CycleTiming::interception_x, 1.0 / mm);
  j["approach_time_s"] = field(&CycleTiming::approach_time);
  j["arrival_time_s"] = field(&CycleTiming::arrival_time);
  j["synchronisation_time_s"] = field(&CycleTiming::synchronisation_time);
  j["return_time_s"] = field(&CycleTiming::return_time);
  j["cycle_time_s"] = field(&CycleTiming::cycle_time);
  j["appendix_d"] = {
      {"mu", d.cycle.root.mu}, {"f", number_or_null(d.cycle.root.f)}, {"g", number_or_null(d.cycle.root.g)}};
  if (d.normalised) {
    const auto& n = *d.normalised;
    j["normalised"] = {{"mu", n.mu},     {"r_im", n.r_im},   {"r_yom", n.r_yom}, {"r_zom", n.r_zom},
                       {"r_m", n.r_m},   {"r_dm", n.r_dm},   {"r_1", n.r_1},     {"r_0", n.r_0},
                       {"r_ap", n.r_ap}, {"r_arr", n.r_arr}, {"r_w", n.r_w},     {"r_id", n.r_id}};
  }
  if (report.spacing) j["spacing_mm"] = *report.spacing / mm;
  j["cycle_rate"] = nlohmann::json::array();
  for (const auto& r : report.rates) j["cycle_rate"].push_back(rate_json(r, report.spacing, c.belt_speed));
  return j;
}

std::string to_text(const DesignReport& report) {
  const auto& d = report.design;
  const auto& c = d.cell;
  std::string s = fmt::format("{}{}\n", c.name, c.description.empty() ? "" : ": " + c.description);
  s += fmt::format("  scheme {}, D = {:.1f} mm, V_r/V_c = {:.3f}, {} frame(s)\n", to_string(c.scheme),
                   c.distance() / mm, c.robot_speed / c.belt_speed, c.vision.frames);
  if (!d.cycle.timing) {
    s += fmt::format("  verdict                  infeasible: {}\n", d.cycle.violated);
  } else {
    const auto& t = *d.cycle.timing;
    const auto& n = *d.normalised;
    s += fmt::format("  analysis time t_im       {:8.3f} s    r_im = {:.3f}\n", t.analysis_time, n.r_im);
    s +=
        fmt::format("  intercept time t_m       {:8.3f} s    r_m  = {:.3f}  (leaves at {:.3f} s after the detection)\n",
                    t.intercept_time, n.r_m, t.departure_time);
    s += fmt::format(
        "  intercept distance d_m   {:8.1f} mm   r_dm = {:.3f}  (upstream limit L1 = {:.1f} mm, r_1 = {:.3f})\n",
        t.intercept_distance / mm, n.r_dm, (c.upstream_limit - c.camera_x) / mm, n.r_1);
    s += fmt::format("  approach / arrival       {:8.3f} s / {:.3f} s\n", t.approach_time, t.arrival_time);
    s += fmt::format("  productive time t_w      {:8.3f} s    r_w  = {:.3f}  (synchronised {:.3f} s)\n",
                     t.productive_time, n.r_w, t.synchronisation_time);
    s += fmt::format("  idle time t_id           {:8.3f} s    r_id = {:.3f}  (held {:.3f} s before leaving)\n",
                     t.idle_time, n.r_id, t.hold_time);
    s += fmt::format("  verdict                  {}\n", to_string(d.verdict));
  }
  if (d.optimal_distance) {
    const double move = *d.optimal_distance - c.distance();
    s += fmt::format("  optimal distance D*      {:8.1f} mm   (the robot {:.1f} mm {})", *d.optimal_distance / mm,
                     std::abs(move) / mm, move >= 0.0 ? "further downstream" : "closer to the camera");
    if (d.optimal_timing) {
      s += fmt::format(": productive time {:.3f} s", d.optimal_timing->productive_time);
      if (d.cycle.timing) {
        // + 0.0 turns a rounded −0 into 0.
        const double gain =
            std::round(100.0 * (d.optimal_timing->productive_time / d.cycle.timing->productive_time - 1.0));
        s += fmt::format(", {:+.0f} %", gain + 0.0);
      }
    }
    s += "\n";
  } else {
    s +=
        "  optimal distance D*      none: no camera distance up to 1000 m puts the interception on the upstream limit\n";
  }
  s += "  cycle rate (detection to back at rest; the spacing below which parts are missed):\n";
  for (const auto& r : report.rates) {
    if (!r.timing) {
      s += fmt::format("    scheme {}: no solution ({})\n", static_cast<int>(r.scheme), r.violated);
      continue;
    }
    s += fmt::format("    scheme {}: cycle {:.3f} s, productive {:.3f} s, min spacing {:.0f} mm, {:.2f} parts/min",
                     static_cast<int>(r.scheme), r.timing->cycle_time, r.timing->productive_time, r.min_spacing / mm,
                     r.max_rate);
    if (report.spacing)
      s += fmt::format("; at {:.0f} mm: {:.2f} parts/min", *report.spacing / mm,
                       parts_per_minute(r, *report.spacing, c.belt_speed));
    s += "\n";
  }
  return s;
}

namespace {

using report::Figure;
using report::Series;

// Fig. 3: the paper's normalised model, the part at the camera when the analysis starts.
Figure intercept_time_figure(const Cell& cell) {
  // Titles are gnuplot enhanced text: _{...} is a subscript.
  Figure f{"Fig. 3: normalised intercept time r_{m} against μ = V_{r}/V_{c}",
           "μ = V_{r} / V_{c}",
           "r_{m} = t_{m} / (D/V_{c})",
           {},
           {}};
  const double d = cell.distance(), scale = d / cell.belt_speed;
  const Vec3 off = cell.home - Vec3(0.0, cell.target_y, cell.target_z + cell.approach_height);
  for (int frames = 1; frames <= 5; ++frames) {
    VisionTiming v = cell.vision;
    v.frames = frames;
    const double r_im = analysis_time(v, cell.belt_speed) / scale;
    Series s{fmt::format("{} frame{} (r_{{im}} = {:.3f})", frames, frames > 1 ? "s" : "", r_im), {}, {}};
    for (int i = 0; i <= 240; ++i) {
      const double mu = 0.2 + 4.8 * i / 240.0;
      const auto root = normalised_intercept_time(mu, r_im, off.y() / d, off.z() / d);
      s.x.push_back(mu);
      s.y.push_back(root.r_m ? *root.r_m : std::numeric_limits<double>::quiet_NaN());
    }
    f.series.push_back(std::move(s));
  }
  return f;
}

// Figs. 4–6: robot and part against time for 1–5 frames, normalised as in the paper.
Figure timing_chart(const Cell& cell, Scheme scheme, std::vector<std::string>& notes) {
  Cell c = cell;
  c.scheme = scheme;
  const double d = c.distance(), scale = d / c.belt_speed;
  Figure f{fmt::format("Fig. {}: control scheme {}, μ = {:.2f}", 3 + static_cast<int>(scheme), static_cast<int>(scheme),
                       c.robot_speed / c.belt_speed),
           "t / (D/V_{c}), from the detection",
           "d / D, from the camera",
           {},
           {}};
  const auto normalised = [&](const std::string& title, const std::vector<std::pair<double, double>>& path) {
    Series s{title, {}, {}};
    for (const auto& [time, x] : path) {
      s.x.push_back(time / scale);
      s.y.push_back((x - c.camera_x) / d);
    }
    return s;
  };
  std::optional<Series> part;  // the same line whatever the frame count: the slowest analysis sets its length
  for (int frames = 1; frames <= 5; ++frames) {
    c.vision.frames = frames;
    const auto cy = cycle(c);
    if (!cy.timing) {
      notes.push_back(fmt::format("scheme {}, {} frames: {}", static_cast<int>(scheme), frames, cy.violated));
      continue;
    }
    f.series.push_back(normalised(fmt::format("robot, {} frame{} (r_{{w}} = {:.3f})", frames, frames > 1 ? "s" : "",
                                              cy.timing->productive_time / scale),
                                  robot_path(c, *cy.timing)));
    part = normalised("part", part_path(c, *cy.timing));
  }
  if (part) f.series.push_back(*part);
  f.markers = {{(c.upstream_limit - c.camera_x) / d, "upstream limit r_{1}"},
               {(c.downstream_limit - c.camera_x) / d, "downstream limit r_{1} + r_{0}"},
               {1.0, "home"}};
  if (scheme != Scheme::home)
    f.markers.push_back({(c.waiting_position().x() - c.camera_x) / d, "waiting position d/D"});
  f.height = 520;
  return f;
}

Figure distance_figure(const DesignReport& r) {
  const auto& cell = r.design.cell;
  const double hi = 2.0 * std::max(cell.distance(), r.design.optimal_distance.value_or(0.0));
  const double lo = std::max(cell.home.x() - cell.upstream_limit, 0.2 * hi) + 1e-3;
  Figure f{"Productive and idle time against the camera-robot distance D", "D (mm)", "time (s)", {}, {}};
  Series productive{"productive time t_{w}", {}, {}}, idle{"idle time t_{id}", {}, {}},
      hold{"held before leaving", {}, {}};
  double top = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double d = lo + (hi - lo) * i / 200.0;
    const auto cy = cycle(with_distance(cell, d));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto* s : {&productive, &idle, &hold}) s->x.push_back(d / mm);
    productive.y.push_back(cy.timing ? cy.timing->productive_time : nan);
    idle.y.push_back(cy.timing ? cy.timing->idle_time : nan);
    hold.y.push_back(cy.timing ? cy.timing->hold_time : nan);
    if (cy.timing) top = std::max(top, cy.timing->productive_time);
  }
  f.series = {productive, idle, hold};
  f.series.push_back({"this cell's D", {cell.distance() / mm, cell.distance() / mm}, {0.0, top}});
  if (r.design.optimal_distance)
    f.series.push_back({"D*", {*r.design.optimal_distance / mm, *r.design.optimal_distance / mm}, {0.0, top}});
  return f;
}

Figure rate_figure(const DesignReport& r) {
  const auto& cell = r.design.cell;
  double widest = 0.0;
  for (const auto& s : r.rates) widest = std::max(widest, s.min_spacing);
  Figure f{"Cycle rate against the spacing of the parts on the belt", "spacing (mm)", "parts per minute", {}, {}};
  for (const auto& s : r.rates) {
    if (!s.timing) continue;
    Series se{fmt::format("scheme {} (from {:.0f} mm: {:.2f} /min)", static_cast<int>(s.scheme), s.min_spacing / mm,
                          s.max_rate),
              {},
              {}};
    for (int i = 0; i <= 300; ++i) {
      const double spacing = widest * (0.25 + 1.75 * i / 300.0);
      se.x.push_back(spacing / mm);
      se.y.push_back(parts_per_minute(s, spacing, cell.belt_speed));
    }
    f.series.push_back(std::move(se));
  }
  return f;
}

std::string fixed(double v, int digits) { return fmt::format("{:.{}f}", v, digits); }

}  // namespace

std::string sweep_html(const DesignReport& r) {
  const auto& d = r.design;
  const auto& c = d.cell;
  report::HtmlPage page(fmt::format("Workcell design: {}", c.name));
  page.paragraph(fmt::format("{} Source: {}. Appendix J's model (eqs. 1–25, as derived again in docs/design.md){}.",
                             c.description, c.source,
                             c.controller.sample_period > 0.0 ? ", extended with the controller's sampling and delays"
                                                              : ", without controller delays"));
  page.heading("The cell as given");
  const auto json = to_json(r);
  std::vector<std::vector<std::string>> rows;
  for (const char* key : {"distance_mm", "speed_ratio", "analysis_time_s", "intercept_time_s", "intercept_distance_mm",
                          "productive_time_s", "idle_time_s", "hold_time_s", "cycle_time_s", "optimal_distance_mm",
                          "optimal_productive_time_s", "verdict", "violated_condition"}) {
    const auto& v = json[key];
    rows.push_back({key, v.is_number() ? fixed(v.get<double>(), 3) : v.is_string() ? v.get<std::string>() : "-"});
  }
  page.table({"quantity", "value"}, rows);
  page.heading("Intercept time against the speed ratio");
  page.figure(intercept_time_figure(c));
  page.heading("Timing charts of the three control schemes");
  std::vector<std::string> notes;
  for (auto s : schemes) page.figure(timing_chart(c, s, notes));
  for (const auto& n : notes) page.paragraph("No solution: " + n);
  page.heading("Camera-robot distance");
  page.paragraph("Below D* the cell is under-sized (the part is met downstream of the upstream limit); above it, "
                 "over-sized (the robot idles while the part reaches the envelope).");
  page.figure(distance_figure(r));
  page.heading("Cycle rate");
  std::vector<std::vector<std::string>> rate_rows;
  for (const auto& s : r.rates) {
    if (!s.timing) {
      rate_rows.push_back({std::to_string(static_cast<int>(s.scheme)), "-", "-", "-", "-", s.violated});
      continue;
    }
    rate_rows.push_back({std::to_string(static_cast<int>(s.scheme)), fixed(s.timing->productive_time, 3),
                         fixed(s.timing->cycle_time, 3), fixed(s.min_spacing / mm, 0), fixed(s.max_rate, 2), ""});
  }
  page.table({"scheme", "productive time (s)", "cycle time (s)", "min spacing (mm)", "parts/min", "note"}, rate_rows);
  if (std::any_of(r.rates.begin(), r.rates.end(), [](const auto& s) { return s.timing.has_value(); }))
    page.figure(rate_figure(r));
  return page.str();
}

}  // namespace workcell::design
