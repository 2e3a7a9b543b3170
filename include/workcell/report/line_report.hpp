#pragma once
// report.html of a line run (`workcell simulate LINE.toml`, docs/line.md): the line's and each
// robot's figures, a Gantt chart of the robots (busy, synchronised, returning, idle) and the parts'
// belt position against time with each robot's reach window.
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "workcell/line/line_simulation.hpp"
#include "workcell/report/plot.hpp"

namespace workcell::report {

// The Gantt chart: a row per robot (y = its index), each state a series of spans [from, to]
// separated by gaps: moving to the part (first move to synchronisation), synchronised, returning,
// idle (from rest to its next first move, and to the end of the line).
Figure line_gantt_figure(const line::LineResult& result, std::span<const line::PartRecord> parts);
// Each part's belt position from its detection until it left the queue, a series per outcome
// (served, missed, rejected), each robot's window as two limit markers.
Figure line_belt_figure(const line::LineResult& result, std::span<const line::PartRecord> parts);

// `charted`: the records the charts draw (a long line's first ones), in arrival order.
std::string line_report_html(const line::LineResult& result, std::span<const line::PartRecord> charted,
                             const nlohmann::ordered_json& summary);

}  // namespace workcell::report
