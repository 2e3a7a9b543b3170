// The controller's ports over the link: what the robot missed is sent again within its limit, and
// the detector's numbered events become one event each.
#include <gtest/gtest.h>

#include "workcell/remote/cell_link.hpp"

namespace workcell::remote {
namespace {

link::RobotConfig config() {
  link::RobotConfig c;
  c.quantum = 1e-5;                           // 0.01 mm a count
  c.sample_period = 0.004;                    // 4 ms
  c.max_increment = 0.004;                    // 400 counts a period
  c.rotation_quantum = 0x1p-16;               // rad a count, exact in binary
  c.max_rotation_increment = 1000 * 0x1p-16;  // 1000 counts a period
  return c;
}

link::RobotState state(link::CommandResult result) {
  link::RobotState s;
  s.ready = true;
  s.command_result = result;
  return s;
}

TEST(CellLinkPorts, ACommandTheRobotMissedGoesAgainWithTheNext) {
  CellLink link(config());
  link.update(state(link::CommandResult::not_ready));
  ASSERT_TRUE(link.alter({100, -50, 0}).accepted());
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{100, -50, 0}));
  link.update(state(link::CommandResult::missed));  // the robot did not apply it
  ASSERT_TRUE(link.alter({100, -50, 0}).accepted());
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{200, -100, 0}));
  EXPECT_EQ(link.resent_commands(), 1u);
  link.update(state(link::CommandResult::applied));
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{0, 0, 0}));  // no alter: hold
}

TEST(CellLinkPorts, WhatIsResentStaysWithinTheRobotsLimitAndTheRestFollows) {
  CellLink link(config());
  link.update(state(link::CommandResult::not_ready));
  ASSERT_TRUE(link.alter({300, 0, 0}).accepted());
  link.take_command();
  link.update(state(link::CommandResult::missed));
  ASSERT_TRUE(link.alter({300, 0, 0}).accepted());
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{400, 0, 0}));  // 600 owed, 400 allowed
  link.update(state(link::CommandResult::applied));
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{200, 0, 0}));
  EXPECT_GT(link.alter({500, 0, 0}).increment, 0.0);  // over the limit: refused before it leaves
  EXPECT_FALSE(link.alter({500, 0, 0}).accepted());
}

TEST(CellLinkPorts, TheRotationIsResentWithinItsOwnLimit) {
  CellLink link(config());
  link.update(state(link::CommandResult::not_ready));
  ASSERT_TRUE(link.alter({{100, 0, 0}, 800}).accepted());
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{{100, 0, 0}, 800}));
  link.update(state(link::CommandResult::over_speed_limit));  // refused: all of it goes again
  ASSERT_TRUE(link.alter({{0, 0, 0}, -300}).accepted());
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{{100, 0, 0}, 500}));
  link.update(state(link::CommandResult::missed));
  ASSERT_TRUE(link.alter({{0, 0, 0}, 900}).accepted());
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{{100, 0, 0}, 1000}));  // 1400 owed, 1000 allowed
  link.update(state(link::CommandResult::applied));
  EXPECT_EQ(link.take_command(), (plant::AlterCounts{{0, 0, 0}, 400}));
  EXPECT_EQ(link.resent_commands(), 2u);
  // Over the wrist's limit: refused before it leaves, and said in degrees.
  const auto reply = link.alter({{0, 0, 0}, -1001});
  EXPECT_EQ(reply.refusal, plant::AlterReply::Refusal::over_rotation_limit);
  EXPECT_EQ(reply.increment, 1001 * 0x1p-16);
  EXPECT_EQ(link.take_command(), plant::AlterCounts{});
}

TEST(CellLinkPorts, EachNumberedDetectorEventIsOneEvent) {
  CellLink link(config());
  link::SensorState s;
  s.resolution = 1e-4;
  s.belt_counts = 1000;
  link.update(s);
  EXPECT_FALSE(link.detection());
  s.detections = 1;
  s.detection_time_ns = 2'000'000'000;
  s.detection_belt_position = 0.1;
  link.update(s);
  ASSERT_TRUE(link.detection());
  EXPECT_DOUBLE_EQ(link.detection()->time, 2.0);
  EXPECT_DOUBLE_EQ(link.detection()->belt_position, 0.1);
  link.update(s);  // the same event repeated
  EXPECT_FALSE(link.detection());
  EXPECT_DOUBLE_EQ(link.belt_position(), 0.1);
}

}  // namespace
}  // namespace workcell::remote
