#include "workcell/control/command_streamer.hpp"

#include <gtest/gtest.h>

#include "fake_ports.hpp"

#include <cmath>
#include <limits>
#include <vector>

using workcell::Vec3;
using namespace workcell;

namespace {

using test_support::RecordingPort;

TEST(CommandStreamer, RoundingNeverAccumulates) {
  // 1000 increments of 0.0123456 mm: truncating each would lose 0.0023456 mm per sample
  // (2.3 mm in all); sending the change of the rounded total stays within half a quantum.
  RecordingPort port;
  control::CommandStreamer s(port, Vec3::Zero());
  const Vec3 r(1.23456e-5, -0.7e-5, 0.0);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(s.send(r).sent);
    EXPECT_LE((port.total() - s.desired()).cwiseAbs().maxCoeff(), 0.5e-5 + 1e-15);
  }
  EXPECT_NEAR(s.desired().x(), 1000 * 1.23456e-5, 1e-12);
}

TEST(CommandStreamer, NonFiniteIsNeverSent) {
  RecordingPort port;
  control::CommandStreamer s(port, Vec3::Zero());
  const auto res = s.send(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  EXPECT_FALSE(res.sent);
  ASSERT_TRUE(res.problem);
  ASSERT_EQ(port.sent.size(), 1u);  // a zero increment: the robot holds
  EXPECT_EQ(port.sent[0], plant::AlterCounts{});
  EXPECT_EQ(s.desired(), Vec3::Zero());
  s.send(Vec3(std::numeric_limits<double>::infinity(), 0, 0));
  EXPECT_EQ(port.total(), Vec3::Zero());
}

TEST(CommandStreamer, ClipsToThePortLimitAndCatchesUp) {
  RecordingPort port;
  control::CommandStreamer s(port, Vec3::Zero());
  const auto res = s.send(Vec3(0.025, 0, 0));  // 2.5 × the limit
  EXPECT_TRUE(res.clipped);
  for (int i = 0; i < 3; ++i) s.send(Vec3::Zero());
  for (const auto& c : port.sent) EXPECT_LE(std::abs(c.position[0]) * 1e-5, 0.01 + 1e-15);
  EXPECT_NEAR(port.total().x(), 0.025, 1e-12);
  EXPECT_EQ(s.clipped_samples(), 2);
}

TEST(CommandStreamer, TheRotationIsRoundedClippedAndCaughtUpOnItsOwn) {
  // 1e-5 rad counts, 0.05 rad a sample at most. A rotation of 0.12 rad goes in three samples,
  // never over the limit, its rounding never accumulating; the position is not held back by it.
  RecordingPort port;
  control::CommandStreamer s(port, Vec3::Zero());
  const auto first = s.send(Vec3(1e-3, 0, 0), 0.12);
  EXPECT_TRUE(first.clipped);
  EXPECT_EQ(port.sent.back().position, (std::array<std::int32_t, 3>{100, 0, 0}));
  EXPECT_GE(port.sent.back().rotation, 4999);  // the limit in counts, rounded down
  for (int i = 0; i < 3; ++i) s.send(Vec3::Zero(), 0.0);
  for (const auto& c : port.sent) EXPECT_LE(std::abs(c.rotation) * port.rotation_quantum(), 0.05 + 1e-15);
  EXPECT_NEAR(port.total_rotation(), 0.12, 1e-12);
  EXPECT_EQ(s.desired_rotation(), 0.12);
  EXPECT_NEAR(s.commanded_rotation(), 0.12, 1e-12);
  for (int i = 0; i < 1000; ++i) {
    s.send(Vec3::Zero(), 1.23456e-5);
    EXPECT_LE(std::abs(port.total_rotation() - s.desired_rotation()), 0.5e-5 + 1e-12);
  }
  // Not a number: nothing is sent but a hold.
  EXPECT_TRUE(s.send(Vec3::Zero(), std::numeric_limits<double>::quiet_NaN()).problem);
  EXPECT_EQ(port.sent.back(), plant::AlterCounts{});
}

}  // namespace
