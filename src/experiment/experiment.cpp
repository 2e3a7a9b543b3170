#include "workcell/experiment/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "workcell/config/data_directory.hpp"
#include "workcell/report/html.hpp"

namespace workcell::experiment {

Cell number(double value, int decimals) {
  if (!std::isfinite(value)) return empty();
  return {value, decimals};
}
Cell text(std::string value) { return {std::move(value), 0}; }
Cell empty() { return {std::monostate{}, 0}; }

namespace {

constexpr const char* measured_note =
    "Measured on this machine with std::chrono::steady_clock: these numbers differ from run to run";

std::string cell_text(const Cell& c) {
  if (!c.shown.empty()) return c.shown;
  if (const auto* d = std::get_if<double>(&c.value)) return fmt::format("{:.{}f}", *d, c.decimals);
  if (const auto* s = std::get_if<std::string>(&c.value)) return *s;
  return "—";
}

nlohmann::ordered_json cell_json(const Cell& c) {
  // Six decimals, as summary.json: no binary noise in the data.
  if (const auto* d = std::get_if<double>(&c.value)) return std::round(*d * 1e6) / 1e6;
  if (const auto* s = std::get_if<std::string>(&c.value)) return *s;
  return nullptr;
}

nlohmann::ordered_json table_json(const Table& t) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& r : t.rows) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (const auto& c : r) row.push_back(cell_json(c));
    rows.push_back(std::move(row));
  }
  return {{"id", t.id}, {"title", t.title}, {"columns", t.columns}, {"rows", rows}, {"note", t.note}};
}

nlohmann::ordered_json tables_json(const std::vector<Table>& tables) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& t : tables) out.push_back(table_json(t));
  return out;
}

// Display width of UTF-8 text: the code points (the tables use —, τ, °, ≈).
std::size_t width(std::string_view s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

void append_table(std::string& out, const Table& t) {
  out += fmt::format("Table {}: {}\n", t.id, t.title);
  std::vector<std::vector<std::string>> cells;
  std::vector<std::size_t> w(t.columns.size());
  for (std::size_t i = 0; i < t.columns.size(); ++i) w[i] = width(t.columns[i]);
  for (const auto& r : t.rows) {
    auto& line = cells.emplace_back();
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) {
      line.push_back(cell_text(r[i]));
      w[i] = std::max(w[i], width(line.back()));
    }
  }
  // " " and s padded to n columns; lines end without trailing blanks.
  auto put = [](std::string& line, const std::string& s, std::size_t n, bool right) {
    const std::size_t fill = n - std::min(n, width(s));
    line.push_back(' ');
    if (right) line.append(fill, ' ');
    line.append(s);
    if (!right) line.append(fill, ' ');
  };
  auto finish = [&out](std::string& line) {
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out.push_back(' ');  // with put's blank: an indent of two
    out.append(line).push_back('\n');
    line.clear();
  };
  std::string line;
  for (std::size_t i = 0; i < w.size(); ++i) put(line, t.columns[i], w[i], false);
  finish(line);
  for (const auto n : w) put(line, std::string(n, '-'), n, false);
  finish(line);
  for (std::size_t r = 0; r < cells.size(); ++r) {
    for (std::size_t i = 0; i < cells[r].size(); ++i)
      put(line, cells[r][i], w[i], std::holds_alternative<double>(t.rows[r][i].value));
    finish(line);
  }
  if (!t.note.empty()) out += "  " + t.note + "\n";
  out += "\n";
}

void append_html_table(report::HtmlPage& page, const Table& t) {
  page.heading(fmt::format("Table {}: {}", t.id, t.title));
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : t.rows) {
    auto& line = rows.emplace_back();
    for (const auto& c : r) line.push_back(cell_text(c));
  }
  page.table(t.columns, rows);
  if (!t.note.empty()) page.paragraph(t.note);
}

}  // namespace

nlohmann::ordered_json to_json(const Experiment& e) {
  nlohmann::ordered_json figures = nlohmann::ordered_json::array();
  for (const auto& f : e.figures) figures.push_back(f.title);
  return {{"experiment", e.id}, {"title", e.title},
          {"notes", e.notes},   {"tables", tables_json(e.tables)},
          {"figures", figures}, {"measured", {{"note", measured_note}, {"tables", tables_json(e.measured)}}}};
}

std::string to_text(const Experiment& e) {
  std::string out = e.title + "\n\n";
  for (const auto& n : e.notes) out += "- " + n + "\n";
  if (!e.notes.empty()) out += "\n";
  for (const auto& d : e.differences)
    out += fmt::format("Differs from the thesis: {}: thesis {}, here {}: {}\n\n", d.quantity, d.thesis, d.here, d.why);
  for (const auto& t : e.tables) append_table(out, t);
  if (!e.measured.empty()) {
    out += fmt::format("{}.\n\n", measured_note);
    for (const auto& t : e.measured) append_table(out, t);
  }
  return out;
}

std::string to_html(const Experiment& e) {
  report::HtmlPage page(e.title);
  if (!e.differences.empty()) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& d : e.differences) rows.push_back({d.quantity, d.thesis, d.here, d.why});
    page.aside_table("Where the thesis differs", {"quantity", "thesis", "here", "why"}, rows);
  }
  for (const auto& f : e.figures) page.figure(f);
  if (!e.zooms.empty()) page.heading("Zoomed");
  for (const auto& f : e.zooms) page.figure(f);
  page.heading("Tables");
  for (const auto& n : e.notes) page.paragraph(n);
  for (const auto& t : e.tables) append_html_table(page, t);
  if (!e.measured.empty()) {
    page.begin_fold("Measured on this machine");
    page.paragraph(measured_note);
    for (const auto& t : e.measured) append_html_table(page, t);
    page.end_fold();
  }
  return page.str();
}

std::filesystem::path shipped_scenario(std::string_view name) {
  return config::data_directory().path / "scenarios" / (std::string(name) + ".toml");
}

std::string cell_label(const std::filesystem::path& cell) {
  const auto relative = std::filesystem::path(cell).lexically_relative(config::data_directory().path);
  const bool inside = !relative.empty() && *relative.begin() != "..";
  return inside ? relative.string() : cell.string();
}

void add_inputs(std::vector<std::filesystem::path>& inputs, const std::filesystem::path& scenario_file,
                const std::vector<std::filesystem::path>& scenario_inputs) {
  const auto add = [&](const std::filesystem::path& file) {
    if (std::ranges::find(inputs, file) == inputs.end()) inputs.push_back(file);
  };
  add(scenario_file);
  for (const auto& file : scenario_inputs) add(file);
}

}  // namespace workcell::experiment
