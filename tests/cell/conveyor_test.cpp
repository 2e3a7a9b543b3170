#include "workcell/cell/conveyor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "workcell/cell/workpiece.hpp"

using namespace workcell::cell;

namespace {

// Advances on a 1 ms grid from where the conveyor is to t_end.
double run_to(Conveyor& c, double t_end) {
  for (auto i = std::lround(c.time() / 1e-3) + 1; static_cast<double>(i) * 1e-3 <= t_end + 1e-12; ++i)
    c.advance(static_cast<double>(i) * 1e-3);
  return c.position();
}

// 0.1 m/s, stopped from `stop` to `restart` s.
ConveyorConfig stop_restart(double stop, double restart) {
  ConveyorConfig cfg;
  cfg.nominal_speed = 0.1;
  cfg.profile = ConveyorConfig::Profile::stop_restart;
  cfg.stop_time = stop;
  cfg.restart_time = restart;
  return cfg;
}

TEST(Conveyor, ConstantSpeedIntegratesExactly) {
  ConveyorConfig cfg;
  cfg.nominal_speed = 0.15;
  Conveyor c(cfg);
  EXPECT_NEAR(run_to(c, 2.0), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(c.speed(), 0.15);
}

TEST(Conveyor, StopAndRestart) {
  Conveyor c(stop_restart(1.0, 2.0));
  run_to(c, 1.5);
  EXPECT_EQ(c.speed(), 0.0);
  const double stopped_at = c.position();
  run_to(c, 1.99);
  EXPECT_EQ(c.position(), stopped_at);
  run_to(c, 3.0);
  EXPECT_DOUBLE_EQ(c.speed(), 0.1);
  EXPECT_NEAR(c.position(), 0.2, 2e-4);  // 1 s + 1 s of running at 0.1 m/s, within one step
}

TEST(Conveyor, AccelerationLimit) {
  ConveyorConfig cfg = stop_restart(0.5, 5.0);
  cfg.max_acceleration = 0.5;  // 0.2 s to stop from 0.1 m/s
  Conveyor c(cfg);
  run_to(c, 0.6);
  EXPECT_NEAR(c.speed(), 0.05, 1e-3);
  run_to(c, 0.8);
  EXPECT_EQ(c.speed(), 0.0);
}

TEST(Conveyor, Steps) {
  ConveyorConfig cfg;
  cfg.nominal_speed = 0.1;
  cfg.profile = ConveyorConfig::Profile::steps;
  cfg.steps = {{1.0, 0.15}, {2.0, 0.05}};
  Conveyor c(cfg);
  EXPECT_DOUBLE_EQ(c.profile_speed(0.5), 0.1);
  EXPECT_DOUBLE_EQ(c.profile_speed(1.5), 0.15);
  EXPECT_DOUBLE_EQ(c.profile_speed(2.5), 0.05);
}

TEST(Conveyor, RegulationErrorHasTheConfiguredSpreadAndIsSeeded) {
  ConveyorConfig cfg;
  cfg.nominal_speed = 0.1;
  cfg.regulation_error = 0.01;
  cfg.regulation_time_constant = 0.2;
  auto stats = [&](std::uint64_t seed) {
    cfg.seed = seed;
    Conveyor c(cfg);
    double sum = 0, sum2 = 0;
    const int n = 200000;
    for (int i = 1; i <= n; ++i) {
      c.advance(i * 0.001);
      const double e = c.speed() / 0.1 - 1.0;
      sum += e;
      sum2 += e * e;
    }
    return std::pair{sum / n, std::sqrt(sum2 / n)};
  };
  const auto [mean, rms] = stats(7);
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(rms, 0.01, 0.0015);
  EXPECT_EQ(stats(7), stats(7));
  EXPECT_NE(stats(7).second, stats(8).second);
}

TEST(BeltEncoder, CountsFloorOfTravel) {
  const BeltEncoder enc(1e-4);
  EXPECT_EQ(enc.counts(0.0), 0);
  EXPECT_EQ(enc.counts(0.00015), 1);
  EXPECT_EQ(enc.counts(0.0459999), 459);
  EXPECT_EQ(enc.counts(-0.00005), -1);
}

TEST(Detector, FiresOnceWhenLeadingEdgeCrosses) {
  Detector d(-0.767);
  EXPECT_FALSE(d.update(0.0, -0.8, 0.0));
  const auto e = d.update(0.1, -0.766, 0.01);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->time, 0.1);
  EXPECT_FALSE(d.update(0.2, -0.7, 0.02));
}

TEST(Conveyor, ANegativeStepRunsTheBeltBackwards) {
  ConveyorConfig cfg;
  cfg.nominal_speed = 0.1;
  cfg.profile = ConveyorConfig::Profile::steps;
  cfg.steps = {{1.0, -0.05}, {2.0, 0.1}};
  Conveyor c(cfg);
  // Each change of speed falls on a fine step, which averages the speeds on either side.
  EXPECT_NEAR(run_to(c, 1.0), 0.1 - 0.5 * 0.15e-3, 1e-12);
  EXPECT_NEAR(run_to(c, 2.0), 0.05, 1e-12);  // 50 mm back
  EXPECT_DOUBLE_EQ(c.speed(), 0.1);
  EXPECT_NEAR(run_to(c, 3.0), 0.15, 1e-12);
}

TEST(Conveyor, RippleDoesNotTurnTheBeltRound) {
  // A ripple larger than the speed, either way, stops the belt at the trough rather than reversing it.
  ConveyorConfig cfg;
  cfg.nominal_speed = 0.02;
  cfg.profile = ConveyorConfig::Profile::steps;
  cfg.steps = {{1.0, -0.02}};
  cfg.ripple_amplitude = 0.05;
  cfg.ripple_period = 0.1;
  Conveyor c(cfg);
  for (int i = 1; i <= 2000; ++i) {
    c.advance(i * 1e-3);
    const double forward = c.time() < 1.0 ? c.speed() : -c.speed();  // along the profile's direction
    EXPECT_GE(forward, 0.0) << c.time();
  }
}

}  // namespace
