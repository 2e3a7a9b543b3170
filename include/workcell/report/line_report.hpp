#pragma once
// report.html of a line run (`workcell simulate LINE.toml`, docs/line.md): the line's and each
// robot's figures, a Gantt chart of the robots (busy, synchronised, returning, idle) and the parts'
// belt position against time with each robot's reach window.
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "workcell/line/line_simulation.hpp"

namespace workcell::report {

// `charted`: the records the charts draw (a long line's first ones), in arrival order.
std::string line_report_html(const line::LineResult& result, std::span<const line::PartRecord> charted,
                             const nlohmann::ordered_json& summary);

}  // namespace workcell::report
