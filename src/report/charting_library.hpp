#pragma once
// The charting library of the interactive plots (uPlot, web/package.json), embedded at configure
// time so that a page needs no network and no other file.
#include <string_view>

namespace workcell::report {

std::string_view charting_script();  // uPlot's minified script
std::string_view charting_style();   // its style sheet

}  // namespace workcell::report
