#include "workcell/report/plot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace workcell::report {

namespace {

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
    plot += fmt::format("$d{} using 1:2 with {} lw 1.5 title {}", i, f.series[i].style, quoted(f.series[i].title));
  }
  for (const auto& m : f.markers) {
    plot += plot.empty() ? "plot " : ", ";
    plot += fmt::format("{:.6g} with lines dt 2 lw 1 lc rgb '#707070' title {}", m.y, quoted(m.title));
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
