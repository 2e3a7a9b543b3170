#include "workcell/config/reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

using ::testing::HasSubstr;
using workcell::config::Document;
using workcell::config::Error;
using workcell::config::Range;

namespace {

// Reads a tiny schema and returns the error text (empty when the document is valid).
std::string check(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    auto doc = Document::from_string(text, "cell.toml");
    for (const auto& o : overrides) doc.set(o);
    auto root = doc.root();
    auto belt = root.table("belt");
    belt.number("speed_mm_s", Range::between(0, 500), "mm/s");
    belt.choice_or("profile", "constant", {"constant", "steps"});
    belt.numbers("home_mm", 3, Range::any(), "mm");
    doc.finish();
    return {};
  } catch (const Error& e) {
    return e.what();
  }
}

const char* kValid = "[belt]\nspeed_mm_s = 100\nhome_mm = [1, 2, 3]\n";

TEST(ConfigReader, AcceptsValidDocument) { EXPECT_EQ(check(kValid), ""); }

TEST(ConfigReader, UnknownKeyNamesFileLineAndKey) {
  const auto e = check("[belt]\nspeed_mm_s = 100\nhome_mm = [1, 2, 3]\nsped = 3\n");
  EXPECT_THAT(e, HasSubstr("cell.toml:4: belt.sped: unknown key"));
  EXPECT_THAT(e, HasSubstr("speed_mm_s"));  // says what is known
}

TEST(ConfigReader, MissingKeyNamesTable) {
  const auto e = check("[belt]\nhome_mm = [1, 2, 3]\n");
  EXPECT_THAT(e, HasSubstr("cell.toml:1: belt.speed_mm_s: missing; expected a number [0, 500] mm/s"));
}

TEST(ConfigReader, MissingTable) { EXPECT_THAT(check("x = 1\n"), HasSubstr("belt: missing table")); }

TEST(ConfigReader, WrongTypeSaysWhatWasExpected) {
  const auto e = check("[belt]\nspeed_mm_s = \"fast\"\nhome_mm = [1, 2, 3]\n");
  EXPECT_THAT(e, HasSubstr("cell.toml:2: belt.speed_mm_s: expected a number [0, 500] mm/s, got a string"));
}

TEST(ConfigReader, OutOfRange) {
  EXPECT_THAT(check("[belt]\nspeed_mm_s = 900\nhome_mm = [1, 2, 3]\n"),
              HasSubstr("cell.toml:2: belt.speed_mm_s: expected a number [0, 500] mm/s, got 900"));
}

TEST(ConfigReader, BadChoiceListsAllowedWords) {
  EXPECT_THAT(check("[belt]\nspeed_mm_s = 1\nprofile = \"zigzag\"\nhome_mm = [1, 2, 3]\n"),
              HasSubstr("cell.toml:3: belt.profile: expected one of \"constant\", \"steps\", got \"zigzag\""));
}

TEST(ConfigReader, ArrayLength) {
  EXPECT_THAT(check("[belt]\nspeed_mm_s = 1\nhome_mm = [1, 2]\n"), HasSubstr("belt.home_mm: expected an array of 3"));
}

TEST(ConfigReader, ReportsEveryProblemAtOnce) {
  const auto e = check("[belt]\nspeed_mm_s = -1\nextra = 1\n");
  EXPECT_THAT(e, HasSubstr("belt.speed_mm_s"));
  EXPECT_THAT(e, HasSubstr("belt.home_mm"));
  EXPECT_THAT(e, HasSubstr("belt.extra"));
}

TEST(ConfigReader, SyntaxErrorHasLine) {
  EXPECT_THAT(check("[belt]\nspeed_mm_s = = 3\n"), HasSubstr("cell.toml:2: not valid TOML"));
}

TEST(ConfigReader, OverrideReplacesValue) {
  EXPECT_EQ(check(kValid, {"belt.speed_mm_s=150"}), "");
  EXPECT_THAT(check(kValid, {"belt.speed_mm_s=600"}), HasSubstr("--set belt.speed_mm_s: expected a number"));
}

TEST(ConfigReader, OverrideBareWordIsString) { EXPECT_EQ(check(kValid, {"belt.profile=steps"}), ""); }

TEST(ConfigReader, OverrideOfUnknownKeyIsRejected) {
  EXPECT_THAT(check(kValid, {"belt.sped=1"}), HasSubstr("--set belt.sped: unknown key"));
}

TEST(ConfigReader, ATableReadTwiceSharesItsKnownKeys) {
  auto doc = Document::from_string(kValid, "cell.toml");
  auto root = doc.root();
  root.table("belt").number("speed_mm_s", Range::any());
  root.table("belt").numbers("home_mm", 3, Range::any());
  EXPECT_NO_THROW(doc.finish());
}

TEST(ConfigReader, IgnoredKeysAreKnownButUnread) {
  auto doc = Document::from_string(kValid + std::string("colour = \"grey\"\n[belt.drive]\nmotor = 3\n"), "cell.toml");
  auto root = doc.root();
  auto belt = root.table("belt");
  belt.number("speed_mm_s", Range::any());
  belt.ignore({"home_mm", "colour", "drive", "length_mm"});  // absent ones are fine too
  EXPECT_NO_THROW(doc.finish());

  auto typo = Document::from_string(kValid + std::string("colur = 1\n"), "cell.toml");
  auto typo_belt = typo.root().table("belt");
  typo_belt.ignore({"speed_mm_s", "home_mm", "colour"});
  try {
    typo.finish();
    FAIL() << "accepted";
  } catch (const Error& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].to_string(),
              "cell.toml:4: belt.colur: unknown key; expected one of \"colour\", \"home_mm\", \"speed_mm_s\"");
  }
}

TEST(ConfigReader, IssuesComeInLineOrder) {
  auto doc = Document::from_string("[a]\nx = \"one\"\nstray = 1\n[b]\ny = \"two\"\n", "cell.toml");
  auto root = doc.root();
  root.table("b").number("y", Range::any());  // read in another order than the file's
  auto a = root.table("a");
  a.number("x", Range::any());
  a.fail("x", "and a second problem on line 2");
  a.number("z", Range::any());  // missing: the table's line
  try {
    doc.finish();
    FAIL() << "accepted";
  } catch (const Error& e) {
    std::vector<std::string> keys;
    for (const auto& i : e.issues()) keys.push_back(i.key + "@" + std::to_string(i.line));
    EXPECT_THAT(keys, ::testing::ElementsAre("a.z@1", "a.x@2", "a.x@2", "a.stray@3", "b.y@5"));
    EXPECT_THAT(e.issues()[2].message, HasSubstr("second problem"));  // equal lines keep their order
    const std::string what = e.what();
    EXPECT_LT(what.find("cell.toml:1:"), what.find("cell.toml:3:"));
    EXPECT_LT(what.find("cell.toml:3:"), what.find("cell.toml:5:"));
  }
}

TEST(ConfigReader, AnErrorBuiltFromIssuesSortsThem) {
  const Error e({{"f", 9, "late", "m"}, {"--set k", 0, "", "override"}, {"f", 2, "early", "m"}});
  ASSERT_EQ(e.issues().size(), 3u);
  EXPECT_EQ(e.issues()[0].line, 0);
  EXPECT_EQ(e.issues()[1].key, "early");
  EXPECT_EQ(e.issues()[2].key, "late");
  EXPECT_EQ(std::string(e.what()), "--set k: override\nf:2: early: m\nf:9: late: m");
}

TEST(ConfigReader, MalformedOverride) {
  EXPECT_THAT(check(kValid, {"belt.speed_mm_s"}), HasSubstr("expected KEY=VALUE"));
  EXPECT_THAT(check(kValid, {"belt.speed_mm_s.deeper=1"}), HasSubstr("is not a table"));
}

}  // namespace
