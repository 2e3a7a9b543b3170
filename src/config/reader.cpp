#include "workcell/config/reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <toml++/toml.h>

namespace workcell::config {

namespace {

constexpr std::string_view kOverridePrefix = "--set ";

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ", ";
    out += '"' + w + '"';
  }
  return out;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

std::string source_of(const toml::node& n, const std::string& fallback) {
  const auto& p = n.source().path;
  return p ? *p : fallback;
}

std::string with_unit(std::string_view unit) { return unit.empty() ? "" : fmt::format(" {}", unit); }

}  // namespace

std::string Issue::to_string() const {
  const bool override = std::string_view(source).starts_with(kOverridePrefix);
  std::string where = source;
  if (line > 0 && !override) where += fmt::format(":{}", line);
  if (override || key.empty()) return fmt::format("{}: {}", where, message);
  return fmt::format("{}: {}: {}", where, key, message);
}

namespace {
std::string join_issues(const std::vector<Issue>& issues) {
  std::string out;
  for (const auto& i : issues) {
    if (!out.empty()) out += '\n';
    out += i.to_string();
  }
  return out;
}

// Readers record issues section by section; a user reads the file top to bottom.
const std::vector<Issue>& sort_by_line(std::vector<Issue>& issues) {
  std::ranges::stable_sort(issues, {}, &Issue::line);
  return issues;
}
}  // namespace

// The base is initialised first, so issues_ takes the sorted list.
Error::Error(std::vector<Issue> issues)
    : std::runtime_error(join_issues(sort_by_line(issues))), issues_(std::move(issues)) {}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return "finite";
}

struct Document::State {
  std::string name;
  toml::table root;
  struct View {
    const toml::table* table;
    std::string path;
    int line;
  };
  std::vector<View> views;
  // Keys read, per table: several views of one table (a table asked for twice) share them.
  std::map<const toml::table*, std::set<std::string, std::less<>>> visited;
  std::vector<Issue> issues;
  std::set<std::string, std::less<>> overridden;  // dotted keys set from the command line
  bool finished = false;
  // Where a key's value came from: "--set KEY" for an override, else the node's file.
  std::string source_for(const std::string& full_key, const toml::node* n) const {
    if (overridden.contains(full_key)) return std::string(kOverridePrefix) + full_key;
    return n ? source_of(*n, name) : name;
  }
};

Document::Document() : state_(std::make_unique<State>()) {}
Document::Document(Document&&) noexcept = default;
Document& Document::operator=(Document&&) noexcept = default;
Document::~Document() = default;

Document Document::from_string(std::string_view text, std::string source_name) {
  Document doc;
  doc.state_->name = source_name;
  try {
    doc.state_->root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw Error({Issue{source_name, static_cast<int>(e.source().begin.line), "",
                       fmt::format("not valid TOML: {}", e.description())}});
  }
  return doc;
}

Document Document::from_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error({Issue{name, 0, "", "no such file"}});
  Document doc;
  doc.state_->name = name;
  try {
    doc.state_->root = toml::parse_file(name);
  } catch (const toml::parse_error& e) {
    throw Error(
        {Issue{name, static_cast<int>(e.source().begin.line), "", fmt::format("not valid TOML: {}", e.description())}});
  }
  return doc;
}

const std::string& Document::source_name() const { return state_->name; }

std::string Document::name() { return root().string_or("name", std::filesystem::path(source_name()).stem().string()); }

void Document::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  const std::string key(assignment.substr(0, eq));
  const std::string source = std::string(kOverridePrefix) + key;
  if (eq == std::string_view::npos || key.empty())
    throw Error({Issue{std::string(kOverridePrefix) + std::string(assignment), 0, "",
                       "expected KEY=VALUE, e.g. conveyor.speed_mm_s=150"}});
  const std::string value(assignment.substr(eq + 1));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, source);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", value);  // a bare word: take it as a string
  }
  toml::table* where = &state_->root;
  std::string_view rest = key;
  for (;;) {
    const auto dot = rest.find('.');
    const std::string part(rest.substr(0, dot));
    if (part.empty()) throw Error({Issue{source, 0, "", "empty component in dotted key"}});
    if (dot == std::string_view::npos) {
      where->insert_or_assign(part, *parsed.get("v"));
      state_->overridden.insert(key);
      break;
    }
    auto* next = where->get(part);
    if (next == nullptr) {
      where->insert(part, toml::table{});
      next = where->get(part);
    }
    if (!next->is_table())
      throw Error({Issue{source, 0, "", fmt::format("'{}' is not a table in {}", part, state_->name)}});
    where = next->as_table();
    rest = rest.substr(dot + 1);
  }
}

Table Document::root() {
  state_->views.push_back({&state_->root, "", 0});
  return Table(this, state_->views.size() - 1);
}

void Document::add_issue(Issue issue) { state_->issues.push_back(std::move(issue)); }

void Document::finish() {
  if (!state_->finished) {
    state_->finished = true;
    std::set<const toml::table*> checked;
    for (const auto& v : state_->views) {
      if (!checked.insert(v.table).second) continue;
      const auto& visited = state_->visited[v.table];
      std::vector<std::string> known(visited.begin(), visited.end());
      for (const auto& [k, node] : *v.table) {
        if (visited.contains(k.str())) continue;
        const std::string full = v.path.empty() ? std::string(k.str()) : v.path + "." + std::string(k.str());
        add_issue({state_->source_for(full, &node), static_cast<int>(node.source().begin.line), full,
                   known.empty() ? "unknown key" : fmt::format("unknown key; expected one of {}", join(known))});
      }
    }
  }
  if (!state_->issues.empty()) throw Error(state_->issues);
}

// ---- Table ----

const std::string& Table::path() const { return doc_->state_->views[index_].path; }

std::string Table::full_key(std::string_view key) const {
  return path().empty() ? std::string(key) : path() + "." + std::string(key);
}

bool Table::has(std::string_view key) const { return doc_->state_->views[index_].table->contains(key); }

int Table::line_of(std::string_view key) const {
  const auto& v = doc_->state_->views[index_];
  if (const auto* n = v.table->get(key)) return static_cast<int>(n->source().begin.line);
  return v.line;
}

void Table::ignore(std::initializer_list<std::string_view> keys) {
  auto& visited = doc_->state_->visited[doc_->state_->views[index_].table];
  for (const auto key : keys) visited.emplace(key);
}

void Table::fail(std::string_view key, std::string message) {
  const auto& v = doc_->state_->views[index_];
  const auto* n = v.table->get(key);
  const std::string full = full_key(key);
  doc_->add_issue({doc_->state_->source_for(full, n), line_of(key), full, std::move(message)});
}

const toml::node* Table::get(std::string_view key, std::string_view expected) {
  const auto& v = doc_->state_->views[index_];
  doc_->state_->visited[v.table].emplace(key);
  const toml::node* n = v.table->get(key);
  if (n == nullptr && !expected.empty()) fail(key, fmt::format("missing; expected {}", expected));
  return n;
}

namespace {
std::optional<double> as_number(const toml::node& n) {
  if (auto f = n.value_exact<double>()) return *f;
  if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
  return std::nullopt;
}
}  // namespace

std::optional<double> Table::optional_number(std::string_view key, Range range, std::string_view unit) {
  const toml::node* n = get(key, "");
  if (n == nullptr) return std::nullopt;
  const std::string expected = fmt::format("a number {}{}", range.describe(), with_unit(unit));
  const auto v = as_number(*n);
  if (!v) {
    fail(key, fmt::format("expected {}, got {}", expected, type_name(*n)));
    return std::nullopt;
  }
  if (!range.contains(*v)) {
    fail(key, fmt::format("expected {}, got {}", expected, *v));
    return std::nullopt;
  }
  return v;
}

double Table::number(std::string_view key, Range range, std::string_view unit) {
  if (!has(key)) {
    get(key, fmt::format("a number {}{}", range.describe(), with_unit(unit)));
    return std::numeric_limits<double>::quiet_NaN();
  }
  return optional_number(key, range, unit).value_or(std::numeric_limits<double>::quiet_NaN());
}

double Table::number_or(std::string_view key, double fallback, Range range, std::string_view unit) {
  return optional_number(key, range, unit).value_or(fallback);
}

std::int64_t Table::integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
  const toml::node* n = get(key, "");
  if (n == nullptr) return fallback;
  const auto v = n->value_exact<std::int64_t>();
  if (!v || *v < lo || *v > hi) {
    fail(key,
         fmt::format("expected an integer in [{}, {}], got {}", lo, hi, v ? fmt::format("{}", *v) : type_name(*n)));
    return fallback;
  }
  return *v;
}

std::int64_t Table::integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
  if (!has(key)) {
    get(key, fmt::format("an integer in [{}, {}]", lo, hi));
    return lo;
  }
  return integer_or(key, lo, lo, hi);
}

bool Table::boolean_or(std::string_view key, bool fallback) {
  const toml::node* n = get(key, "");
  if (n == nullptr) return fallback;
  const auto v = n->value_exact<bool>();
  if (!v) {
    fail(key, fmt::format("expected true or false, got {}", type_name(*n)));
    return fallback;
  }
  return *v;
}

std::string Table::string_or(std::string_view key, std::string_view fallback) {
  const toml::node* n = get(key, "");
  if (n == nullptr) return std::string(fallback);
  const auto v = n->value_exact<std::string>();
  if (!v) {
    fail(key, fmt::format("expected a string, got {}", type_name(*n)));
    return std::string(fallback);
  }
  return *v;
}

std::string Table::string(std::string_view key) {
  if (!has(key)) {
    get(key, "a string");
    return {};
  }
  return string_or(key, "");
}

std::string Table::choice_or(std::string_view key, std::string_view fallback, const std::vector<std::string>& allowed) {
  if (!has(key)) {
    get(key, "");
    return std::string(fallback);
  }
  const std::string v = string_or(key, fallback);
  for (const auto& a : allowed)
    if (a == v) return v;
  fail(key, fmt::format("expected one of {}, got \"{}\"", join(allowed), v));
  return std::string(fallback);
}

std::string Table::choice(std::string_view key, const std::vector<std::string>& allowed) {
  if (!has(key)) {
    get(key, fmt::format("one of {}", join(allowed)));
    return allowed.front();
  }
  return choice_or(key, allowed.front(), allowed);
}

std::optional<std::vector<double>> Table::optional_numbers(std::string_view key, std::size_t count, Range range,
                                                           std::string_view unit) {
  const toml::node* n = get(key, "");
  if (n == nullptr) return std::nullopt;
  const std::string expected =
      fmt::format("an array of {} numbers {}{}", count == 0 ? std::string("one or more") : fmt::format("{}", count),
                  range.describe(), with_unit(unit));
  const toml::array* arr = n->as_array();
  if (arr == nullptr || (count != 0 && arr->size() != count) || arr->empty()) {
    fail(key,
         fmt::format("expected {}, got {}", expected, arr ? fmt::format("{} elements", arr->size()) : type_name(*n)));
    return std::nullopt;
  }
  std::vector<double> out;
  for (const auto& el : *arr) {
    const auto v = as_number(el);
    if (!v || !range.contains(*v)) {
      fail(key, fmt::format("expected {}, element {} is {}", expected, out.size(),
                            v ? fmt::format("{}", *v) : type_name(el)));
      return std::nullopt;
    }
    out.push_back(*v);
  }
  return out;
}

std::vector<double> Table::numbers(std::string_view key, std::size_t count, Range range, std::string_view unit) {
  if (!has(key)) {
    get(key, fmt::format("an array of {} numbers", count));
    return std::vector<double>(count, std::numeric_limits<double>::quiet_NaN());
  }
  return optional_numbers(key, count, range, unit)
      .value_or(std::vector<double>(count, std::numeric_limits<double>::quiet_NaN()));
}

std::vector<std::string> Table::strings(std::string_view key) {
  const toml::node* n = get(key, "an array of one or more strings");
  if (n == nullptr) return {};
  const toml::array* arr = n->as_array();
  if (arr == nullptr || arr->empty()) {
    fail(key, fmt::format("expected an array of one or more strings, got {}",
                          arr ? std::string("an empty array") : type_name(*n)));
    return {};
  }
  std::vector<std::string> out;
  for (const auto& el : *arr) {
    const auto v = el.value_exact<std::string>();
    if (!v) {
      fail(key, fmt::format("expected an array of strings, element {} is {}", out.size(), type_name(el)));
      return {};
    }
    out.push_back(*v);
  }
  return out;
}

std::optional<Table> Table::optional_table(std::string_view key) {
  const toml::node* n = get(key, "");
  if (n == nullptr) return std::nullopt;
  if (!n->is_table()) {
    fail(key, fmt::format("expected a table, got {}", type_name(*n)));
    return std::nullopt;
  }
  auto& views = doc_->state_->views;
  views.push_back({n->as_table(), full_key(key), static_cast<int>(n->source().begin.line)});
  return Table(doc_, views.size() - 1);
}

Table Table::table(std::string_view key) {
  if (auto t = optional_table(key)) return *t;
  if (!has(key)) fail(key, "missing table");
  // Hand back an empty table so reading can go on and collect further issues.
  static const toml::table empty;
  auto& views = doc_->state_->views;
  views.push_back({&empty, full_key(key), line_of(key)});
  return Table(doc_, views.size() - 1);
}

std::vector<Table> Table::tables(std::string_view key) {
  const toml::node* n = get(key, "");
  std::vector<Table> out;
  if (n == nullptr) return out;
  const toml::array* arr = n->as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) {
    fail(key, fmt::format("expected an array of tables, got {}", type_name(*n)));
    return out;
  }
  auto& views = doc_->state_->views;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& el = *arr->get(i);
    views.push_back({el.as_table(), fmt::format("{}[{}]", full_key(key), i), static_cast<int>(el.source().begin.line)});
    out.push_back(Table(doc_, views.size() - 1));
  }
  return out;
}

}  // namespace workcell::config
