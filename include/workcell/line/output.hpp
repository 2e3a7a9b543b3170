#pragma once
// A line run's files: parts.csv (one row per part) and summary.json (per robot and for the line);
// formats in docs/line.md.
#include <nlohmann/json.hpp>
#include <ostream>

#include "workcell/line/line_simulation.hpp"

namespace workcell::line {

// Fixed decimals, so the same run gives the same bytes.
void write_parts_csv(const LineResult& result, std::ostream& out);
// The same, a row at a time (a run's records handed to a sink).
void write_parts_csv_header(std::ostream& out);
void write_parts_csv_row(const PartRecord& record, const LineScenario& line, std::ostream& out);
nlohmann::ordered_json line_summary_json(const LineResult& result);

}  // namespace workcell::line
