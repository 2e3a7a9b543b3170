// Issue 16: the docs cover every key the shipped files use and every column of the trace. A key or
// column the docs do not mention fails the test by name.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "support/cli.hpp"
#include "support/paths.hpp"

namespace fs = std::filesystem;
using workcell::test::slurp;

namespace {

const fs::path kSource = workcell::test::source_dir();

// Every dotted key of a table; an array of tables adds its elements' keys under its own.
void dotted_keys(const toml::table& table, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    out.insert(name);
    if (const auto* t = node.as_table()) dotted_keys(*t, name + ".", out);
    if (const auto* a = node.as_array())
      for (const auto& element : *a)
        if (const auto* t = element.as_table()) dotted_keys(*t, name + ".", out);
  }
}

std::set<std::string> keys_of(const std::string& folder) {
  std::set<std::string> keys;
  for (const auto& file : fs::directory_iterator(kSource / folder))
    if (file.path().extension() == ".toml") dotted_keys(toml::parse_file(file.path().string()), "", keys);
  return keys;
}

// The parts end to end: a chain of operator+ on short literals trips GCC 12's false -Wrestrict.
std::string join(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (const auto part : parts) out += part;
  return out;
}

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// `word` in `text`, not as part of a longer name.
bool mentions(const std::string& text, const std::string& word) {
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const bool starts = at == 0 || !word_char(text[at - 1]);
    const auto end = at + word.size();
    if (starts && (end == text.size() || !word_char(text[end]))) return true;
  }
  return false;
}

// A document cut where a heading or a TOML table header starts: the line that opens each, and
// what follows until the next.
struct Section {
  std::string header;
  std::string body;
};
std::vector<Section> sections(const std::string& doc) {
  std::vector<Section> out{{"", ""}};
  std::istringstream in(doc);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("#") || line.starts_with("["))
      out.push_back({line, ""});
    else
      out.back().body += line + "\n";
  }
  return out;
}

// A key a.b.c is documented when a doc names it whole (`a.b.c`, a line "a.b.c = " of a TOML
// example, or a section about [a.b.c], a table), or a section about [a] (or [a.b]) names the rest
// of it (b and c, or c).
bool documented(const std::vector<std::string>& docs, const std::string& key) {
  for (const auto& doc : docs) {
    if (mentions(doc, join({"`", key, "`"})) || doc.starts_with(join({key, " ="})) ||
        doc.find(join({"\n", key, " ="})) != std::string::npos)
      return true;
    for (const auto& s : sections(doc))
      if (s.header.find(join({"[", key, "]"})) != std::string::npos) return true;
    for (auto dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
      const std::string table = join({"[", key.substr(0, dot), "]"});
      std::vector<std::string> rest;
      std::istringstream parts(key.substr(dot + 1));
      for (std::string part; std::getline(parts, part, '.');) rest.push_back(part);
      for (const auto& s : sections(doc)) {
        if (s.header.find(table) == std::string::npos) continue;
        bool all = true;
        for (const auto& part : rest) all = all && mentions(s.body, part);
        if (all) return true;
      }
    }
  }
  return false;
}

std::vector<std::string> docs(std::initializer_list<const char*> names) {
  std::vector<std::string> out;
  for (const char* name : names) out.push_back(slurp(kSource / "docs" / name));
  return out;
}

TEST(DocsCoverage, EveryKeyOfTheShippedScenariosIsInScenarioMd) {
  const auto scenario = docs({"scenario.md", "line.md"});  // line.md: the line scenarios' keys
  for (const auto& key : keys_of("scenarios")) EXPECT_TRUE(documented(scenario, key)) << key;
}

TEST(DocsCoverage, EveryKeyOfTheShippedCellsIsDocumented) {
  // A cell file is a scenario's cell with appendix J's own keys (docs/design.md).
  const auto cell = docs({"scenario.md", "design.md"});
  for (const auto& key : keys_of("cells")) EXPECT_TRUE(documented(cell, key)) << key;
}

TEST(DocsCoverage, EveryKeyOfTheShippedRobotsIsInRobotMd) {
  const auto robot = docs({"robot.md"});
  for (const auto& key : keys_of("robots")) EXPECT_TRUE(documented(robot, key)) << key;
}

// Numbered columns (q1_deg … q6_deg) are documented once, with J for the number.
std::string generic(const std::string& column) { return std::regex_replace(column, std::regex("[1-6]"), "J"); }

class TraceColumns : public workcell::test::CliTest {};

TEST_F(TraceColumns, EveryColumnOfASimulatedRunIsInFormatsMd) {
  // The feedback loop closed, on the dynamic arm: every kind of column at once.
  const auto r = run("simulate " + (kSource / "scenarios/thesis-cell-feedback.toml").string() +
                     " --quiet --set robot.arm=dynamic --out " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto trace = slurp(dir_ / "out" / "trace.csv");
  std::set<std::string> columns;
  std::istringstream header(trace.substr(0, trace.find('\n')));
  for (std::string c; std::getline(header, c, ',');) columns.insert(c);
  // Every shipped scenario's, as the golden results hold them.
  for (const auto& golden : fs::directory_iterator(kSource / "tests/golden")) {
    const auto text = slurp(golden.path() / "trace.csv");
    std::istringstream line(text.substr(0, text.find('\n')));
    for (std::string c; std::getline(line, c, ',');) columns.insert(c);
  }
  EXPECT_TRUE(columns.contains("feedback_output_mm") && columns.contains("saturated_joints"));
  const auto formats = slurp(kSource / "docs/formats.md");
  for (const auto& c : columns)
    EXPECT_TRUE(mentions(formats, join({"`", c, "`"})) || mentions(formats, join({"`", generic(c), "`"}))) << c;
}

}  // namespace
