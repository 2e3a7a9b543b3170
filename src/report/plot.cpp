#include "workcell/report/plot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace workcell::report {

namespace {

// Tableau's ten colours with its olive (hard to read on white) replaced by black.
constexpr std::string_view kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                         "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#000000"};

// gnuplot's dash type for a marker: limits dashed, stations dash-dotted, references dotted.
std::string_view gnuplot_dash(Marker::Kind kind) {
  switch (kind) {
    case Marker::Kind::limit: return "dt (8,4)";
    case Marker::Kind::station: return "dt (10,3,2,3)";
    case Marker::Kind::reference: return "dt (2,3)";
  }
  return "";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

std::string script_for(const Figure& f) {
  std::string s = fmt::format("set terminal svg size {},{} dynamic enhanced font 'sans,12' background rgb 'white'\n"
                              "set title {}\nset xlabel {}\nset ylabel {}\nset grid\nset key outside right top\n"
                              "set datafile missing 'nan'\n",
                              f.width, f.height, quoted(f.title), quoted(f.x_label), quoted(f.y_label));
  // A margin above and below, so that no line sits on the border.
  s += "set offsets graph 0, graph 0, graph 0.05, graph 0.05\n";
  if (!f.y_categories.empty()) {
    std::string tics;
    for (std::size_t i = 0; i < f.y_categories.size(); ++i)
      tics += fmt::format("{}{} {}", i ? ", " : "", quoted(f.y_categories[i]), i);
    s += fmt::format("set ytics ({})\nset yrange [-0.5:{}]\nset offsets 0, 0, 0, 0\n", tics,
                     static_cast<double>(f.y_categories.size()) - 0.5);
  }
  for (std::size_t i = 0; i < f.series.size(); ++i) {
    s += fmt::format("$d{} << EOD\n", i);
    const auto& se = f.series[i];
    for (std::size_t j = 0; j < se.x.size() && j < se.y.size(); ++j)
      s += std::isfinite(se.y[j]) ? fmt::format("{:.6g} {:.6g}\n", se.x[j], se.y[j])
                                  : fmt::format("{:.6g} nan\n", se.x[j]);
    s += "EOD\n";
  }
  std::string plot;
  for (std::size_t i = 0; i < f.series.size(); ++i) {
    plot += plot.empty() ? "plot " : ", ";
    plot += fmt::format("$d{} using 1:2 with {} lw {} lc rgb '{}' title {}", i, f.series[i].style,
                        f.series[i].line_width, series_colour(i), quoted(f.series[i].title));
  }
  for (const auto& m : f.markers) {
    plot += plot.empty() ? "plot " : ", ";
    plot += fmt::format("{:.6g} with lines {} lw 1.5 lc rgb '{}' title {}", m.y, gnuplot_dash(m.kind),
                        marker_colour(m.kind), quoted(m.title));
  }
  return s + plot + "\n";
}

// Runs a command and returns what it printed, or throws.
std::string run(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + command);
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  if (pclose(pipe) != 0) throw std::runtime_error(fmt::format("'{}' failed: {}", command, out.substr(0, 400)));
  return out;
}

}  // namespace

std::string_view series_colour(std::size_t i) { return kPalette[i % std::size(kPalette)]; }

std::string_view marker_colour(Marker::Kind kind) {
  switch (kind) {
    case Marker::Kind::limit: return "#8b0000";
    case Marker::Kind::station: return "#00695c";
    case Marker::Kind::reference: return "#555555";
  }
  return "#555555";
}

bool gnuplot_available() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

std::string render_svg(const Figure& figure) {
  static int counter = 0;
  const auto path = std::filesystem::temp_directory_path() /
                    fmt::format("workcell-plot-{}-{}.gp", static_cast<long>(getpid()), counter++);
  {
    std::ofstream script(path);
    script << script_for(figure);
    if (!script) throw std::runtime_error("cannot write " + path.string());
  }
  std::string svg;
  try {
    svg = run(fmt::format("gnuplot '{}' 2>&1", path.string()));
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
  std::filesystem::remove(path);
  const auto start = svg.find("<svg");
  if (start == std::string::npos) throw std::runtime_error("gnuplot printed no SVG: " + svg.substr(0, 400));
  return svg.substr(start);
}

}  // namespace workcell::report
