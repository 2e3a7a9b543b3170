#pragma once
// Reading TOML files (scenarios, robot descriptions, parts libraries) with errors that name the
// file, the line and the dotted key, and say what was expected. Every problem in a document is
// collected before anything is built from it, so a user sees all of them at once.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace workcell::config {

// One problem found in a document.
struct Issue {
  std::string source;  // file path, or "--set KEY" for a command-line override
  int line = 0;        // 1-based; 0 when the problem has no line (a missing table, an override)
  std::string key;     // dotted key, e.g. "conveyor.speed_mm_s"
  std::string message;
  std::string to_string() const;
};

// Thrown once per document with every issue it has, in line order (issues on one line as recorded).
class Error : public std::runtime_error {
 public:
  explicit Error(std::vector<Issue> issues);
  const std::vector<Issue>& issues() const { return issues_; }

 private:
  std::vector<Issue> issues_;
};

// An allowed interval for a number; bounds are inclusive unless marked open.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range any() { return {}; }
  static Range at_least(double lo) { return {lo}; }
  static Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true}; }
  static Range between(double lo, double hi) { return {lo, hi}; }
  Range with_lo_open() const {
    Range r = *this;
    r.lo_open = true;
    return r;
  }
  bool contains(double v) const;
  std::string describe() const;
};

class Document;

// A view of one TOML table inside a Document. Reading a key marks it as known; keys never read
// are reported as unknown by Document::finish().
class Table {
 public:
  const std::string& path() const;  // dotted path of this table ("" for the root)
  bool has(std::string_view key) const;

  double number(std::string_view key, Range range, std::string_view unit = {});
  double number_or(std::string_view key, double fallback, Range range, std::string_view unit = {});
  std::optional<double> optional_number(std::string_view key, Range range, std::string_view unit = {});
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);
  bool boolean_or(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string string_or(std::string_view key, std::string_view fallback);
  // One of the listed words; the error lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed);
  std::string choice_or(std::string_view key, std::string_view fallback, const std::vector<std::string>& allowed);
  // An array of exactly `count` numbers (count 0: any length, at least one).
  std::vector<double> numbers(std::string_view key, std::size_t count, Range range, std::string_view unit = {});
  std::optional<std::vector<double>> optional_numbers(std::string_view key, std::size_t count, Range range,
                                                      std::string_view unit = {});
  // A required array of one or more strings.
  std::vector<std::string> strings(std::string_view key);

  Table table(std::string_view key);                          // required sub-table
  std::optional<Table> optional_table(std::string_view key);  // absent: nullopt
  std::vector<Table> tables(std::string_view key);            // array of tables; absent: empty

  // Marks keys as known without reading them: keys that another reader of the same file uses (a
  // scenario's run settings, in a design cell). Their values are not checked, and a sub-table among
  // them is accepted with whatever it holds.
  void ignore(std::initializer_list<std::string_view> keys);

  // Records a problem with a key of this table (for checks that involve several keys).
  void fail(std::string_view key, std::string message);
  // Line of a key (or of this table when the key is absent).
  int line_of(std::string_view key) const;

 private:
  friend class Document;
  Table(Document* doc, std::size_t index) : doc_(doc), index_(index) {}
  const toml::node* get(std::string_view key, std::string_view expected);
  std::string full_key(std::string_view key) const;
  Document* doc_;
  std::size_t index_;
};

// A parsed TOML document with optional command-line overrides.
class Document {
 public:
  static Document from_file(const std::filesystem::path& file);
  static Document from_string(std::string_view text, std::string source_name);
  Document(Document&&) noexcept;
  Document& operator=(Document&&) noexcept;
  ~Document();

  const std::string& source_name() const;
  // The root's `name`, or the file's stem when it gives none: what every file kind is called by.
  std::string name();

  // Applies "dotted.key=value"; the value is read as a TOML value, and as a bare string when it is
  // not one (so --set path.model=minimum-time works). Throws Error for a malformed assignment.
  void set(std::string_view assignment);

  Table root();
  // Records an issue; used by Table and by callers that check whole-document rules.
  void add_issue(Issue issue);
  // Reports unknown keys and throws Error if any issue was recorded.
  void finish();

 private:
  friend class Table;
  Document();
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace workcell::config
