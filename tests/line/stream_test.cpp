#include "workcell/line/stream.hpp"

#include <gtest/gtest.h>

#include <map>

namespace workcell::line {
namespace {

constexpr double kBeltSpeed = 0.1;  // m/s

TEST(PartStream, FixedSpacingArrivesEverySpacingOverTheBeltSpeed) {
  StreamConfig c;
  c.kind = StreamConfig::Kind::fixed;
  c.parts = 5;
  c.first_arrival = 2.0;
  c.spacing = 1.6;
  const auto parts = generate_stream(c, kBeltSpeed);
  ASSERT_EQ(parts.size(), 5u);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(parts[i].id, static_cast<int>(i) + 1);
    EXPECT_NEAR(parts[i].arrival, 2.0 + 16.0 * static_cast<double>(i), 1e-12);
  }
}

TEST(PartStream, PoissonKeepsTheMinimumGapAndTheMeanRate) {
  StreamConfig c;
  c.kind = StreamConfig::Kind::poisson;
  c.parts = 20000;
  c.rate = 0.1;     // a part every 10 s on average
  c.min_gap = 0.3;  // 3 s at 0.1 m/s
  const auto parts = generate_stream(c, kBeltSpeed);
  double smallest = 1e9;
  for (std::size_t i = 1; i < parts.size(); ++i) smallest = std::min(smallest, parts[i].arrival - parts[i - 1].arrival);
  EXPECT_GE(smallest, 3.0 - 1e-9);
  EXPECT_LT(smallest, 3.05);  // the exponential part reaches down to the gap
  const double mean = (parts.back().arrival - parts.front().arrival) / static_cast<double>(parts.size() - 1);
  EXPECT_NEAR(mean, 10.0, 0.2);  // 20000 gaps, σ of the mean 7/√20000 ≈ 0.05 s
}

TEST(PartStream, TypesFollowTheirSharesAndPosesStayInTheirRanges) {
  StreamConfig c;
  c.parts = 10000;
  c.types = {{"rectangle", 3.0}, {"gear", 1.0}};
  c.lateral_lo = -0.02, c.lateral_hi = 0.05;
  c.theta_lo = -0.5, c.theta_hi = 0.25;
  std::map<std::string, int> counts;
  for (const auto& p : generate_stream(c, kBeltSpeed)) {
    ++counts[p.type];
    EXPECT_GE(p.lateral, -0.02);
    EXPECT_LE(p.lateral, 0.05);
    EXPECT_GE(p.theta, -0.5);
    EXPECT_LE(p.theta, 0.25);
  }
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_NEAR(counts["rectangle"] / 10000.0, 0.75, 0.015);  // σ ≈ 0.004
}

TEST(PartStream, TheSameSeedGivesTheSameStreamAndAnotherSeedAnother) {
  StreamConfig c;
  c.kind = StreamConfig::Kind::poisson;
  c.parts = 50;
  c.types = {{"a", 1.0}, {"b", 1.0}};
  c.lateral_lo = -0.05, c.lateral_hi = 0.05;
  const auto once = generate_stream(c, kBeltSpeed), again = generate_stream(c, kBeltSpeed);
  c.seed = 2;
  const auto other = generate_stream(c, kBeltSpeed);
  int differing = 0;
  for (std::size_t i = 0; i < once.size(); ++i) {
    EXPECT_EQ(once[i].arrival, again[i].arrival);
    EXPECT_EQ(once[i].type, again[i].type);
    EXPECT_EQ(once[i].lateral, again[i].lateral);
    differing += once[i].arrival != other[i].arrival;
  }
  EXPECT_GT(differing, 40);
}

TEST(PartStream, AListIsTakenInArrivalOrder) {
  StreamConfig c;
  c.kind = StreamConfig::Kind::list;
  c.list = {{0, "late", 30.0, 0.0, 0.0}, {0, "early", 5.0, 0.01, 0.2}};
  const auto parts = generate_stream(c, kBeltSpeed);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].type, "early");
  EXPECT_EQ(parts[0].id, 1);
  EXPECT_EQ(parts[1].type, "late");
  EXPECT_EQ(parts[0].lateral, 0.01);
}

}  // namespace
}  // namespace workcell::line
