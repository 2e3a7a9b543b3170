// Robot files: the shipped ones load; malformed ones are rejected with file, line and key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/robot/model.hpp"

namespace workcell::robot {
namespace {

std::string shipped_text() {
  std::ifstream in(support::robot_file("puma560"));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Parses `text` and returns the issues it is rejected with (none if it is accepted).
std::vector<config::Issue> issues_of(const std::string& text) {
  try {
    parse_robot(text, "bad.toml");
  } catch (const config::Error& e) {
    return e.issues();
  }
  return {};
}

::testing::AssertionResult has_issue(const std::vector<config::Issue>& issues, const std::string& key, int line,
                                     const std::string& words) {
  for (const auto& i : issues)
    if (i.source == "bad.toml" && i.key == key && i.line == line && i.message.find(words) != std::string::npos)
      return ::testing::AssertionSuccess();
  auto r = ::testing::AssertionFailure() << "no issue " << key << " at line " << line << " with \"" << words
                                         << "\"; got:";
  for (const auto& i : issues) r << "\n  " << i.to_string();
  return r;
}

TEST(RobotFiles, TheShippedModelsLoad) {
  const RobotModel corke = support::puma560();
  EXPECT_EQ(corke.name, "puma560");
  EXPECT_TRUE(corke.links && corke.drives);
  EXPECT_FALSE(corke.torque_limit_source.empty());
  EXPECT_EQ(corke.poses.size(), 4U);
  EXPECT_NEAR(corke.joints[2].d, 0.15005, 1e-15);
  EXPECT_NEAR((*corke.drives)[1].gear_ratio, 107.815, 1e-12);
  EXPECT_NEAR(corke.max_joint_torque()[1], 186.4, 1e-3);
  const RobotModel thesis = support::puma560_thesis();
  EXPECT_TRUE(thesis.encoders && thesis.coupling);
  EXPECT_FALSE(thesis.links || thesis.drives);
  EXPECT_NEAR(thesis.joints[1].d, 0.14909, 1e-15);
  EXPECT_EQ(thesis.joints[2].sign, -1);
  EXPECT_THROW(thesis.max_joint_torque(), std::invalid_argument);
}

TEST(RobotFiles, AnUnknownKeyIsReportedWithItsLine) {
  const std::string text = replace_once(shipped_text(), "a_m = 0.4318\n", "a_m = 0.4318\ncolour = \"red\"\n");
  EXPECT_TRUE(has_issue(issues_of(text), "joint[1].colour", line_of(text, "colour"), "unknown key"));
}

TEST(RobotFiles, AMissingKeyIsReportedAtItsTable) {
  const std::string text = replace_once(shipped_text(), "d_m = 0.15005\n", "");
  const int table_line = line_of(text, "name = \"elbow\"") - 1;
  EXPECT_TRUE(has_issue(issues_of(text), "joint[2].d_m", table_line, "missing"));
}

TEST(RobotFiles, AWrongTypeIsReported) {
  const std::string text = replace_once(shipped_text(), "mass_kg = 17.4", "mass_kg = \"heavy\"");
  EXPECT_TRUE(has_issue(issues_of(text), "joint[1].link.mass_kg", line_of(text, "heavy"), "got a string"));
}

TEST(RobotFiles, OutOfRangeValuesAreReported) {
  std::string text = replace_once(shipped_text(), "mass_kg = 4.8", "mass_kg = -4.8");
  text = replace_once(text, "alpha_deg = -90.0", "alpha_deg = 400.0");
  text = replace_once(text, "gear_ratio = 71.923", "gear_ratio = 0");
  text = replace_once(text, "coulomb_nm = [0.126, -0.071]", "coulomb_nm = [-0.126, -0.071]");
  text = replace_once(text, "limits_deg = [-110.0, 170.0]", "limits_deg = [170.0, -110.0]");
  const auto issues = issues_of(text);
  EXPECT_TRUE(has_issue(issues, "joint[2].link.mass_kg", line_of(text, "mass_kg = -4.8"), ">= 0"));
  EXPECT_TRUE(has_issue(issues, "joint[2].alpha_deg", line_of(text, "alpha_deg = 400"), "[-360, 360]"));
  EXPECT_TRUE(has_issue(issues, "joint[4].drive.gear_ratio", line_of(text, "gear_ratio = 0"), "non-zero"));
  EXPECT_TRUE(has_issue(issues, "joint[1].drive.coulomb_nm", line_of(text, "[-0.126"), "Tc+ >= 0"));
  EXPECT_TRUE(has_issue(issues, "joint[3].limits_deg", line_of(text, "[170.0, -110.0]"), "lower < upper"));
  EXPECT_EQ(issues.size(), 5U);
}

TEST(RobotFiles, LengthsAnArmCannotHaveAreRefused) {
  // Issue 15: a_m = 1e308 was accepted, and inverse kinematics then answered q = 0 within limits.
  std::string text = replace_once(shipped_text(), "a_m = 0.4318", "a_m = 1e308");
  const auto issues = issues_of(text);
  EXPECT_TRUE(has_issue(issues, "joint[1].a_m", line_of(text, "a_m = 1e308"), "[-10, 10] m, got 1e+308"));
  EXPECT_EQ(issues.size(), 1U);
}

TEST(RobotFiles, SectionsMustBeGivenForEveryJointOrNone) {
  const std::string shipped = shipped_text();
  const auto drive = shipped.find("[joint.drive]", shipped.find("name = \"wrist bend\""));
  const auto end = shipped.find("[[joint]]", drive);
  const std::string text = shipped.substr(0, drive) + shipped.substr(end);
  EXPECT_TRUE(has_issue(issues_of(text), "joint[4].drive", line_of(text, "name = \"wrist bend\"") - 1,
                        "the other joints have"));
}

TEST(RobotFiles, SixJointsAndValidTomlAreRequired) {
  const std::string shipped = shipped_text();
  const std::string five = shipped.substr(0, shipped.rfind("[[joint]]"));
  const auto issues = issues_of(five);
  ASSERT_EQ(issues.size(), 1U);
  EXPECT_EQ(issues[0].key, "joint");
  EXPECT_NE(issues[0].message.find("got 5"), std::string::npos);
  const auto broken = issues_of(replace_once(shipped, "d_m = 0.15005", "d_m = = 0.15005"));
  ASSERT_EQ(broken.size(), 1U);
  EXPECT_EQ(broken[0].line, line_of(shipped, "d_m = 0.15005"));
}

TEST(RobotFiles, ErrorsNameTheFileTheyCameFrom) {
  const auto path = std::filesystem::temp_directory_path() / "workcell_robot_bad.toml";
  std::ofstream(path) << replace_once(shipped_text(), "name = \"puma560\"", "name = 560");
  try {
    load_robot(path);
    FAIL() << "accepted";
  } catch (const config::Error& e) {
    ASSERT_EQ(e.issues().size(), 1U);
    EXPECT_EQ(e.issues()[0].source, path.string());
    EXPECT_EQ(e.issues()[0].key, "name");
    EXPECT_NE(std::string(e.what()).find(path.string() + ":"), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(RobotFiles, NamesAreLookedUpInTheRobotsFolder) {
  EXPECT_EQ(resolve_robot("puma560-thesis"), robots_directory() / "puma560-thesis.toml");
  EXPECT_EQ(resolve_robot(support::robot_file("puma560").string()), support::robot_file("puma560"));
  EXPECT_THROW(resolve_robot("puma999"), std::invalid_argument);
  EXPECT_THROW(resolve_robot("no/such/file.toml"), std::invalid_argument);
}

}  // namespace
}  // namespace workcell::robot
