#include "workcell/report/html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>

#include "charting_library.hpp"

namespace workcell::report {

namespace {

std::string table_html(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table>\n<tr>";
  for (const auto& h : header) out += "<th>" + escape_html(h) + "</th>";
  out += "</tr>\n";
  for (const auto& r : rows) {
    out += "<tr>";
    for (const auto& c : r) out += "<td>" + escape_html(c) + "</td>";
    out += "</tr>\n";
  }
  return out + "</table>\n";
}

// A JSON array of numbers, six significant digits, null for a gap.
std::string numbers_json(const std::vector<double>& v, std::size_t n) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ',';
    out += std::isfinite(v[i]) ? fmt::format("{:.6g}", v[i]) : "null";
  }
  return out + "]";
}

// Labels are written for gnuplot's enhanced text (r_{im}, V_{r}); the canvas draws plain text.
std::string plain_text(const std::string& label) {
  static const std::regex markup(R"(([_^])\{([^}]*)\})");
  return std::regex_replace(label, markup, "$1$2");
}

std::string series_json(const std::string& title, const std::vector<double>& x, const std::vector<double>& y,
                        std::string_view colour, std::string_view dash, bool lines, bool points, double width) {
  const auto n = std::min(x.size(), y.size());
  return fmt::format(R"({{"title":{},"colour":"{}","dash":"{}","lines":{},"points":{},"width":{},"x":{},"y":{}}})",
                     nlohmann::json(plain_text(title)).dump(), colour, dash, lines, points, width, numbers_json(x, n),
                     numbers_json(y, n));
}

std::string_view canvas_dash(Marker::Kind kind) {
  switch (kind) {
    case Marker::Kind::limit: return "dashed";
    case Marker::Kind::station: return "dashdot";
    case Marker::Kind::reference: return "dotted";
  }
  return "solid";
}

// What the page's script draws: every series with its own x (uPlot's mode 2), the markers as
// lines across the series' x range.
std::string plot_json(const Figure& f) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : f.series)
    for (double x : s.x)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  std::string series;
  for (std::size_t i = 0; i < f.series.size(); ++i) {
    const auto& s = f.series[i];
    const bool points = s.style == "points" || s.style == "linespoints";
    if (!series.empty()) series += ',';
    series += series_json(s.title, s.x, s.y, series_colour(i), "solid", s.style != "points", points, s.line_width);
  }
  if (lo <= hi)
    for (const auto& m : f.markers) {
      if (!series.empty()) series += ',';
      series += series_json(m.title.empty() ? "0" : m.title, {lo, hi}, {m.y, m.y}, marker_colour(m.kind),
                            canvas_dash(m.kind), true, false, 1.5);
    }
  const std::string json = fmt::format(
      R"({{"title":{},"x_label":{},"y_label":{},"height":{},"y_categories":{},"series":[{}]}})",
      nlohmann::json(plain_text(f.title)).dump(), nlohmann::json(plain_text(f.x_label)).dump(),
      nlohmann::json(plain_text(f.y_label)).dump(), f.height, nlohmann::json(f.y_categories).dump(), series);
  // Inside <script>, "</" would end the element; "<\/" is the same JSON.
  std::string out;
  for (std::size_t i = 0; i < json.size(); ++i) {
    out += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') out += '\\';
  }
  return out;
}

// Draws every figure.plot with uPlot, then marks <body data-plots="N"> for the browser test.
constexpr const char* kPlotScript = R"js(
(function () {
  const dashes = {solid: [], dashed: [8, 4], dotted: [2, 3], dashdot: [10, 3, 2, 3]};
  let drawn = 0;
  // Mode 2 joins a series' points across its gaps (its own clips them along x only, as if x were
  // sorted): a series with gaps is drawn as its runs between them.
  const runs = (u, i, i0, i1) => {
    const [xs, ys] = u.data[i];
    const [xKey, yKey] = u.series[i].facets.map(f => f.scale);
    const stroke = new Path2D();
    let pen = false;
    for (let j = i0; j <= i1; j++) {
      if (xs[j] == null || ys[j] == null) { pen = false; continue; }
      const px = u.valToPos(xs[j], xKey, true), py = u.valToPos(ys[j], yKey, true);
      if (pen) stroke.lineTo(px, py); else stroke.moveTo(px, py);
      pen = true;
    }
    return {stroke, fill: null, clip: null, band: null, gaps: null, flags: 0};
  };
  for (const fig of document.querySelectorAll('figure.plot')) {
    const spec = JSON.parse(fig.querySelector('script.plot-data').textContent);
    const host = fig.querySelector('.chart');
    const cats = spec.y_categories.length ? spec.y_categories : null;
    const yAxis = {label: spec.y_label, size: 70};
    if (cats) {
      yAxis.splits = () => cats.map((_, i) => i);
      yAxis.values = (u, splits) => splits.map(i => cats[i] ?? '');
      yAxis.size = 100;
    }
    const opts = {
      mode: 2,
      title: spec.title,
      width: Math.max(host.clientWidth, 400),
      height: spec.height,
      scales: {x: {time: false}, y: cats ? {range: [-0.5, cats.length - 0.5]} : {}},
      axes: [{label: spec.x_label}, yAxis],
      series: [{}].concat(spec.series.map(s => ({
        label: s.title,
        stroke: s.colour,
        width: s.width,
        dash: dashes[s.dash],
        paths: s.lines ? (s.y.includes(null) || s.x.includes(null) ? runs : undefined) : () => null,
        points: {show: s.points, size: 6, stroke: s.colour, fill: s.colour},
      }))),
      cursor: {drag: {x: true, y: true, uni: 30}},
    };
    new uPlot(opts, [null].concat(spec.series.map(s => [s.x, s.y])), host);
    drawn++;
  }
  document.body.dataset.plots = String(drawn);
})();
)js";

}  // namespace

std::string escape_html(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

HtmlPage::HtmlPage(std::string title) : title_(std::move(title)) {}

void HtmlPage::heading(std::string_view text) { body_ += fmt::format("<h2>{}</h2>\n", escape_html(text)); }

void HtmlPage::paragraph(std::string_view text) { body_ += fmt::format("<p>{}</p>\n", escape_html(text)); }

void HtmlPage::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  body_ += table_html(header, rows);
}

void HtmlPage::aside_table(std::string_view heading, const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  aside_ += fmt::format("<h2>{}</h2>\n", escape_html(heading)) + table_html(header, rows);
}

void HtmlPage::begin_fold(std::string_view summary) {
  body_ += fmt::format("<details>\n<summary>{}</summary>\n", escape_html(summary));
}

void HtmlPage::end_fold() { body_ += "</details>\n"; }

void HtmlPage::figure(const Figure& figure) {
  body_ +=
      "<figure class=\"plot\">\n<div class=\"chart\"></div>\n<script type=\"application/json\" class=\"plot-data\">" +
      plot_json(figure) + "</script>\n<div class=\"printed\">";
  try {
    body_ += render_svg(figure);
  } catch (const std::runtime_error& e) {
    body_ += fmt::format("<p class=\"missing\">Figure \"{}\" not drawn for printing: {} (install gnuplot-nox)</p>",
                         escape_html(figure.title), escape_html(e.what()));
  }
  body_ += "</div>\n</figure>\n";
}

std::string HtmlPage::str() const {
  const std::string layout = aside_.empty() ? "<main>\n" + body_ + "</main>\n"
                                            : "<div class=\"layout\">\n<main>\n" + body_ + "</main>\n<aside>\n" +
                                                  aside_ + "</aside>\n</div>\n";
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{0}</title>\n<style>\n{2}\n"
      "body {{ font-family: sans-serif; max-width: 1400px; margin: 2em auto; padding: 0 1em; color: #222; }}\n"
      "table {{ border-collapse: collapse; margin: 1em 0; }}\n"
      "td, th {{ border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }}\n"
      "th {{ background: #eee; }}\nfigure {{ margin: 1em 0; }}\n.missing {{ color: #a00; }}\n"
      ".layout {{ display: flex; gap: 1.5em; align-items: flex-start; }}\n"
      ".layout main {{ flex: 1; min-width: 0; }}\n"
      ".layout aside {{ flex: 0 0 28em; position: sticky; top: 0; }}\n"
      "details {{ margin: 1em 0; }}\nsummary {{ cursor: pointer; font-weight: bold; }}\n"
      ".printed {{ display: none; }}\n"
      "@media print {{ .chart {{ display: none; }} .printed {{ display: block; }} .layout {{ display: block; }}\n"
      "  .printed svg {{ max-width: 100%; height: auto; }} details > * {{ display: block; }} }}\n"
      "</style>\n</head>\n<body>\n<h1>{0}</h1>\n{1}<script>\n{3}\n</script>\n<script>{4}</script>\n</body>\n</html>\n",
      escape_html(title_), layout, charting_style(), charting_script(), kPlotScript);
}

}  // namespace workcell::report
