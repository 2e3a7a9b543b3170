#pragma once
// A self-contained HTML page: headings, tables, and figures drawn as interactive plots by the
// embedded charting library (charting_library.hpp), with gnuplot's SVG printed in their place.
#include <string>
#include <utility>
#include <vector>

#include "workcell/report/plot.hpp"

namespace workcell::report {

std::string escape_html(std::string_view text);

class HtmlPage {
 public:
  explicit HtmlPage(std::string title);
  void heading(std::string_view text);
  void paragraph(std::string_view text);
  // A table; cells are plain text (escaped here).
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  // An interactive plot (drag to zoom, double-click to reset, click a legend entry to hide its
  // series); on paper gnuplot's SVG of it, or a note saying why that could not be drawn.
  void figure(const Figure& figure);
  // A table of key figures beside the page's plots.
  void aside_table(std::string_view heading, const std::vector<std::string>& header,
                   const std::vector<std::vector<std::string>>& rows);
  // What is added until end_fold() is folded away (<details>) under `summary`.
  void begin_fold(std::string_view summary);
  void end_fold();
  std::string str() const;

 private:
  std::string title_;
  std::string body_, aside_;
};

}  // namespace workcell::report
