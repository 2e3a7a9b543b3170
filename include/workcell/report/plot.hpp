#pragma once
// Line plots: the data of an interactive plot in an HTML report (html.hpp), and the same plot drawn
// by gnuplot (Debian's gnuplot-nox) as SVG, the page's printed fallback.
#include <string>
#include <vector>

namespace workcell::report {

struct Series {
  std::string title;
  std::vector<double> x, y;
  std::string style = "lines";  // a gnuplot style: lines, points, linespoints, steps
  double line_width = 1.5;      // px on the page, gnuplot's lw on paper (a Gantt chart's bars: thick)
};

struct Marker {  // a horizontal reference line
  // Distinct things drawn distinctly: zero or a target, a limit of the envelope, a station.
  enum class Kind { reference, limit, station };
  double y = 0.0;
  std::string title;
  Kind kind = Kind::reference;
};

struct Figure {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<Marker> markers;
  int width = 960, height = 420;
  std::vector<std::string> y_categories{};  // when set, y = i is y_categories[i] (a timeline of phases)
};

// The i-th series' colour: readable on white and told apart (no yellow), the same in both renderings.
std::string_view series_colour(std::size_t i);
std::string_view marker_colour(Marker::Kind kind);

bool gnuplot_available();
// The figure as an <svg> element. Throws std::runtime_error when gnuplot is missing or fails.
std::string render_svg(const Figure& figure);

}  // namespace workcell::report
