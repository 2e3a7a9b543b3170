#pragma once
#include <filesystem>
#include <string_view>
// An experiment: a set of simulated runs summed up as tables (the thesis's value beside the
// simulated one wherever the thesis gives one), figures and notes, printed as text, JSON or an
// HTML page. Experiments are named and listed in a registry so the CLI can run any of them.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "workcell/report/plot.hpp"

namespace workcell::experiment {

// One table cell: empty (not applicable, or the thesis gives nothing), a number shown with a fixed
// number of decimals, or text (the thesis's printed ranges, a status, a reason).
struct Cell {
  std::variant<std::monostate, double, std::string> value;
  int decimals = 1;
  std::string shown = {};  // when set, printed in place of the value (experiment.json keeps the value)
};
Cell number(double value, int decimals);  // a non-finite value becomes an empty cell
Cell text(std::string value);
Cell empty();

struct Table {
  std::string id;  // "4.2", "sync", …: stable, for programs reading experiment.json
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;  // each as long as `columns`
  std::string note;                     // how to read it, what was assumed
};

// Where a number here and the thesis's differ, and why (docs/experiments.md says more).
struct Difference {
  std::string quantity, thesis, here, why;
};

struct Experiment {
  std::string id, title;
  std::vector<std::string> notes;
  std::vector<Table> tables;    // reproducible: the same code gives the same numbers
  std::vector<Table> measured;  // timings on this machine: they differ from run to run
  std::vector<report::Figure> figures;
  // For the page and the text only: zooms of the figures, and the differences from the thesis.
  std::vector<report::Figure> zooms;
  std::vector<Difference> differences;
  // The files it read (scenarios, the robot files and parts library they name), for run.json.
  std::vector<std::filesystem::path> inputs;
};

// {"experiment", "title", "notes", "tables": [{id, title, columns, rows, note}], "figures": [titles],
//  "measured": {"note", "tables": [...]}}. Numbers are rounded to six decimals, empty cells are null.
nlohmann::ordered_json to_json(const Experiment& e);
// The tables as aligned text, the measured ones last and labelled as such.
std::string to_text(const Experiment& e);
// A self-contained page: the figures and their zooms, the differences from the thesis beside
// them, then the notes and tables, the measured ones folded.
std::string to_html(const Experiment& e);

// The experiments the CLI knows, by id.
struct Entry {
  std::string id;
  std::string description;
  std::function<Experiment()> run;  // with the experiment's full default options
};
const std::vector<Entry>& registry();
const Entry* find(std::string_view id);  // nullptr when unknown

// A shipped scenario (scenarios/NAME.toml in the data directory), and how a cell file is named in
// an experiment's notes: relative to the data directory when it is one of those.
std::filesystem::path shipped_scenario(std::string_view name);
std::string cell_label(const std::filesystem::path& cell);

// A loaded scenario's file and every file it read, in `inputs` without repeats.
void add_inputs(std::vector<std::filesystem::path>& inputs, const std::filesystem::path& scenario_file,
                const std::vector<std::filesystem::path>& scenario_inputs);

}  // namespace workcell::experiment
