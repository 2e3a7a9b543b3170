#include "workcell/report/line_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "workcell/report/html.hpp"

namespace workcell::report {

namespace {

constexpr double kGap = std::numeric_limits<double>::quiet_NaN();  // a break in a series

std::string percent(const nlohmann::ordered_json& fraction) {
  return fmt::format("{:.1f}", 100.0 * fraction.get<double>());
}

// A span [from, to] at height y, then a break, so that one series draws many spans.
void add_span(Series& s, double from, double to, double y) {
  if (!(to > from)) return;
  s.x.insert(s.x.end(), {from, to, kGap});
  s.y.insert(s.y.end(), {y, y, kGap});
}

// The charts' time axis ends with the line, or when the last charted part left the queue.
double chart_end(const line::LineResult& result, std::span<const line::PartRecord> parts) {
  return parts.empty() ? result.duration : std::max(parts.back().left_queue, result.duration);
}

}  // namespace

Figure line_gantt_figure(const line::LineResult& result, std::span<const line::PartRecord> parts) {
  const auto& robots = result.scenario.robots;
  Figure f{"Robots (Gantt chart)", "time (s)", "robot", {}, {}};
  for (const auto& r : robots) f.y_categories.push_back(r.name);
  f.height = 120 + 60 * static_cast<int>(robots.size());
  Series busy{"moving to the part", {}, {}, "lines"}, synchronised{"synchronised", {}, {}, "lines"},
      returning{"returning", {}, {}, "lines"}, idle{"idle", {}, {}, "lines"};
  std::vector<double> rest_since(robots.size(), 0.0);
  const double end = chart_end(result, parts);
  for (const auto& p : parts) {
    if (!p.robot || !p.first_move || !p.sync_start || !p.sync_end || !p.back_at_rest) continue;
    const auto k = static_cast<std::size_t>(*p.robot);
    const double y = static_cast<double>(k);
    add_span(idle, rest_since[k], *p.first_move, y);
    add_span(busy, *p.first_move, *p.sync_start, y);
    add_span(synchronised, *p.sync_start, *p.sync_end, y);
    add_span(returning, *p.sync_end, *p.back_at_rest, y);
    rest_since[k] = *p.back_at_rest;
  }
  for (std::size_t k = 0; k < robots.size(); ++k)
    add_span(idle, rest_since[k], std::max(end, rest_since[k]), static_cast<double>(k));
  for (auto* s : {&busy, &synchronised, &returning, &idle}) s->line_width = 10;
  f.series = {busy, synchronised, returning, idle};
  return f;
}

Figure line_belt_figure(const line::LineResult& result, std::span<const line::PartRecord> parts) {
  const double v = result.scenario.belt_speed();
  Figure f{"Parts along the belt", "time (s)", "belt position (mm)", {}, {}};
  Series served{"served", {}, {}, "lines"}, missed{"missed", {}, {}, "lines"}, rejected{"rejected", {}, {}, "lines"};
  for (const auto& p : parts) {
    const double from = p.detection.value_or(p.part.arrival);
    const double to = std::max(p.left_queue, from);
    auto& s = p.outcome == line::Outcome::served ? served : p.outcome == line::Outcome::missed ? missed : rejected;
    s.x.insert(s.x.end(), {from, to, kGap});
    s.y.insert(s.y.end(), {p.capture_position * 1e3, (p.capture_position + v * (to - from)) * 1e3, kGap});
  }
  f.series = {served, missed, rejected};
  // Each robot's window, its start and its end across the chart, in a colour of its own.
  const double end = chart_end(result, parts);
  for (const auto& r : result.scenario.robots) {
    Series window{r.name + " window", {}, {}, "lines"};
    for (const double edge : {r.window_start(), r.window_end()}) {
      window.x.insert(window.x.end(), {0.0, end, kGap});
      window.y.insert(window.y.end(), {edge * 1e3, edge * 1e3, kGap});
    }
    f.series.push_back(window);
  }
  return f;
}

std::string line_report_html(const line::LineResult& result, std::span<const line::PartRecord> charted,
                             const nlohmann::ordered_json& summary) {
  const auto& line = result.scenario;
  HtmlPage page(fmt::format("workcell line: {}", line.name));
  if (!line.description.empty()) page.paragraph(line.description);
  const auto& l = summary["line"];
  page.aside_table("Line", {"quantity", "value"},
                   {{"allocation", summary["allocation"].get<std::string>()},
                    {"parts arrived", l["parts_arrived"].dump()},
                    {"served", l["parts_served"].dump()},
                    {"missed", l["parts_missed"].dump()},
                    {"rejected", l["parts_rejected"].dump()},
                    {"parts per minute", fmt::format("{:.3f}", l["parts_per_minute"].get<double>())},
                    {"utilisation (%)", percent(l["utilisation"])},
                    {"duration (s)", fmt::format("{:.3f}", l["duration_s"].get<double>())}});
  std::vector<std::vector<std::string>> robots;
  for (const auto& r : summary["robots"])
    robots.push_back({r["name"].get<std::string>(), r["parts_served"].dump(), percent(r["busy_fraction"]),
                      percent(r["synchronised_fraction"]), percent(r["returning_fraction"]),
                      percent(r["idle_fraction"])});
  page.heading("Robots");
  page.table({"robot", "served", "busy (% of the line's time)", "synchronised (%)", "returning (%)", "idle (%)"},
             robots);
  if (charted.size() < static_cast<std::size_t>(l["parts_arrived"].get<int>()))
    page.paragraph(fmt::format("The charts show the first {} parts.", charted.size()));
  page.figure(line_gantt_figure(result, charted));
  page.figure(line_belt_figure(result, charted));
  return page.str();
}

}  // namespace workcell::report
