// The belt's speed from its encoder: the thesis's window measure, and the Kalman filter that
// averages the encoder's quantisation out while it follows the drive (control/belt_estimator.hpp).
#include "workcell/control/belt_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "workcell/cell/conveyor.hpp"

namespace workcell::control {
namespace {

constexpr double kTau = 0.0288;       // s, the controller's sample period
constexpr double kResolution = 1e-4;  // m, the regulated-belt scenario's 0.1 mm encoder
constexpr double kFineStep = kTau / 29;

// Runs a belt and both estimators over `seconds`, sampling the encoder every τs; returns the speed
// errors' RMS after `settle` s (m/s) and the innovations' mean and RMS (m), for the Kalman filter.
struct Errors {
  double window_rms = 0, kalman_rms = 0, innovation_mean = 0, innovation_rms = 0, max_kalman = 0;
};
Errors run(const cell::ConveyorConfig& belt_config, double seconds, double settle, BeltEstimatorConfig kalman) {
  cell::Conveyor belt(belt_config);
  const cell::BeltEncoder encoder(kResolution);
  BeltEstimatorConfig window;
  BeltEstimator by_window(window);
  kalman.method = BeltEstimatorConfig::Method::kalman;
  BeltEstimator by_kalman(kalman);
  Errors e;
  int n = 0;
  const int samples = static_cast<int>(seconds / kTau);
  for (int k = 0; k < samples; ++k) {
    const double t = k * kTau;
    while (belt.time() < t - 1e-12) belt.advance(belt.time() + kFineStep);
    const auto counts = encoder.counts(belt.position());
    const double w = by_window.update(counts, kResolution, t).speed;
    const auto est = by_kalman.update(counts, kResolution, t);
    if (t < settle) continue;
    ++n;
    e.window_rms += (w - belt.speed()) * (w - belt.speed());
    e.kalman_rms += (est.speed - belt.speed()) * (est.speed - belt.speed());
    e.max_kalman = std::max(e.max_kalman, std::abs(est.speed - belt.speed()));
    e.innovation_mean += est.innovation;
    e.innovation_rms += est.innovation * est.innovation;
  }
  e.window_rms = std::sqrt(e.window_rms / n);
  e.kalman_rms = std::sqrt(e.kalman_rms / n);
  e.innovation_mean /= n;
  e.innovation_rms = std::sqrt(e.innovation_rms / n);
  return e;
}

TEST(BeltEstimator, TheWindowIsTheCountsOverTheLastNSamplesOverTheirTime) {
  BeltEstimatorConfig c;
  c.window = 3;
  BeltEstimator w(c);
  EXPECT_EQ(w.update(0, kResolution, 0.0).speed, 0.0);  // one reading: no speed yet
  EXPECT_NEAR(w.update(100, kResolution, 0.1).speed, 0.1, 1e-12);
  EXPECT_NEAR(w.update(300, kResolution, 0.2).speed, 0.15, 1e-12);
  EXPECT_NEAR(w.update(600, kResolution, 0.3).speed, 0.2, 1e-12);   // (600 − 0) over 0.3 s
  EXPECT_NEAR(w.update(1000, kResolution, 0.4).speed, 0.3, 1e-12);  // (1000 − 100) over 0.3 s
  EXPECT_EQ(w.latest().innovation, 0.0);
}

TEST(BeltEstimator, OnASteadyBeltTheKalmanFilterAveragesTheQuantisationOut) {
  cell::ConveyorConfig belt;
  belt.nominal_speed = 0.15;
  const Errors e = run(belt, 10.0, 1.0, {});
  // The window's one-sample measure jitters by a count in τs (3.5 mm/s); the filter's error is a
  // fraction of it. Measured: window 1.39 mm/s RMS, Kalman 0.37 mm/s (largest 0.68 mm/s).
  EXPECT_GT(e.window_rms, 1e-3);
  EXPECT_LT(e.kalman_rms, e.window_rms / 3);
  EXPECT_LT(e.max_kalman, 1e-3);
  // Its innovations are the quantisation it cannot predict: centred, about resolution/√12.
  EXPECT_LT(std::abs(e.innovation_mean), 0.01e-3);
  EXPECT_LT(e.innovation_rms, 0.06e-3);
}

// The regulated-belt scenario's drive: 1 % regulation error (0.5 s), a 0.5 mm/s ripple of 0.8 s.
cell::ConveyorConfig regulated_drive(std::uint64_t seed) {
  cell::ConveyorConfig belt;
  belt.nominal_speed = 0.15;
  belt.regulation_error = 0.01;
  belt.regulation_time_constant = 0.5;
  belt.ripple_amplitude = 0.5e-3;
  belt.ripple_period = 0.8;
  belt.seed = seed;
  return belt;
}

TEST(BeltEstimator, OnARegulatedRipplingBeltTheKalmanFilterIsCloserToTheTrueSpeed) {
  const Errors e = run(regulated_drive(42), 20.0, 1.0, {});
  // Measured: window 1.42 mm/s RMS, Kalman 0.65 mm/s.
  EXPECT_LT(e.kalman_rms, e.window_rms / 2);
}

TEST(BeltEstimator, WithTheDrivesRegulationModelledTheFilterNeedsNoTuningOfItsRandomWalk) {
  // The same drive, over three seeds. The random walk alone must be tuned to it: measured RMS
  // 0.65 mm/s at 3 mm/s per √s, 1.23–1.51 at 0.1–0.3. With the drive's spec (1 %, 0.5 s) as the
  // regulation error's model, the setpoint's random walk hardly matters: 0.62–0.67 from 0.1 to 3.
  for (const std::uint64_t seed : {42u, 7u, 99u}) {
    const cell::ConveyorConfig belt = regulated_drive(seed);
    BeltEstimatorConfig tuned;  // the random walk at its default, 3 mm/s per √s
    const double random_walk = run(belt, 20.0, 1.0, tuned).kalman_rms;
    BeltEstimatorConfig untuned;
    untuned.speed_noise = 0.1e-3;
    EXPECT_GT(run(belt, 20.0, 1.0, untuned).kalman_rms, 1.5 * random_walk) << seed;
    for (const double speed_noise : {0.1e-3, 3e-3}) {
      BeltEstimatorConfig modelled;
      modelled.speed_noise = speed_noise;
      modelled.regulation = 0.01;
      modelled.regulation_time_constant = 0.5;
      EXPECT_LT(run(belt, 20.0, 1.0, modelled).kalman_rms, 1.05 * random_walk) << seed << " " << speed_noise;
    }
  }
}

TEST(BeltEstimator, TheKalmanFilterFollowsASpeedStepWithinHalfASecond) {
  cell::ConveyorConfig belt;
  belt.nominal_speed = 0.1;
  belt.profile = cell::ConveyorConfig::Profile::steps;
  belt.steps = {{2.0, 0.15}};
  belt.max_acceleration = 1.0;  // 50 mm/s more in 50 ms
  const Errors settled = run(belt, 5.0, 2.55, {});
  // Half a second after the step ends the filter is within 1 mm/s of the belt (measured 0.54).
  EXPECT_LT(settled.max_kalman, 1e-3);
}

TEST(BeltEstimator, AfterAnAbruptStopTheKalmanFilterRestartsItsSpeedAndSeesNoReversal) {
  // Stop-restart's belt: 100 mm/s to 0 in about 10 ms. The random walk cannot explain the first
  // short reading; the filter restarts the speed from the readings and is within 1 mm/s of the
  // stopped belt two samples on (the window of 4 needs 4), and a settled estimate either side of 0
  // on a belt that stands still is not a belt running backwards.
  cell::ConveyorConfig config;
  config.nominal_speed = 0.1;
  config.profile = cell::ConveyorConfig::Profile::stop_restart;
  config.stop_time = 2.0;
  config.restart_time = 3.0;
  config.max_acceleration = 10.0;
  // The same with the drive regulating to 1 % and the filter given that model (and a slow setpoint
  // walk): the regulation error it had estimated restarts with the speed, it is not left to decay
  // (left, the stopped belt read up to 0.39 mm/s; measured now at most 6·10⁻⁶ mm/s either way).
  for (const double regulation : {0.0, 0.01}) {
    config.regulation_error = regulation;
    cell::Conveyor belt(config);
    const cell::BeltEncoder encoder(kResolution);
    BeltEstimatorConfig c;
    c.method = BeltEstimatorConfig::Method::kalman;
    c.regulation = regulation;
    if (regulation > 0.0) c.speed_noise = 0.1e-3;
    BeltEstimator kalman(c);
    double worst_stopped = 0.0;
    for (int k = 0; k * kTau < 2.9; ++k) {
      const double t = k * kTau;
      while (belt.time() < t - 1e-12) belt.advance(belt.time() + kFineStep);
      const auto est = kalman.update(encoder.counts(belt.position()), kResolution, t);
      EXPECT_FALSE(est.reversed) << t;
      if (t > 2.0 + 3 * kTau) worst_stopped = std::max(worst_stopped, std::abs(est.speed));
    }
    EXPECT_LT(worst_stopped, 0.1e-3) << regulation;
  }
}

TEST(BeltEstimator, ABeltRunningBackwardsIsReportedByBoth) {
  BeltEstimatorConfig c;
  BeltEstimator window(c);
  c.method = BeltEstimatorConfig::Method::kalman;
  BeltEstimator kalman(c);
  bool window_saw = false, kalman_saw = false;
  for (int k = 0; k < 40; ++k) {
    // 100 mm/s forward for 20 samples, then 50 mm/s backwards.
    const double mm = k < 20 ? 100 * k * kTau : 100 * 20 * kTau - 50 * (k - 20) * kTau;
    const auto counts = static_cast<std::int64_t>(std::floor(mm * 1e-3 / kResolution));
    const bool w = window.update(counts, kResolution, k * kTau).reversed;
    const bool f = kalman.update(counts, kResolution, k * kTau).reversed;
    if (k < 20) {
      EXPECT_FALSE(w || f) << k;
    } else {
      window_saw |= w;
      kalman_saw |= f;
    }
  }
  EXPECT_TRUE(window_saw);
  EXPECT_TRUE(kalman_saw);
}

TEST(BeltEstimator, ThePartsTravelIsTheReadingsForTheWindowAndTheFilteredPositionsForKalman) {
  BeltEstimatorConfig c;
  BeltEstimator window(c);
  c.method = BeltEstimatorConfig::Method::kalman;
  BeltEstimator kalman(c);
  for (int k = 0; k <= 100; ++k) {
    // 0.1 m/s with a 0.1 mm encoder: 28.8 counts a sample, each reading floored.
    const auto counts = static_cast<std::int64_t>(std::floor(0.1 * k * kTau / kResolution));
    window.update(counts, kResolution, k * kTau);
    kalman.update(counts, kResolution, k * kTau);
  }
  const auto now = static_cast<std::int64_t>(std::floor(0.1 * 100 * kTau / kResolution));
  EXPECT_DOUBLE_EQ(window.travel_since(now - 50, kResolution), 50 * kResolution);
  // The filter's position is the true one within a fraction of a count.
  EXPECT_NEAR(kalman.travel_since(0, kResolution), 0.1 * 100 * kTau - kResolution / 2, 0.3 * kResolution);
}

TEST(BeltEstimator, ReadingsAtTheSameTimeChangeNothing) {
  BeltEstimatorConfig c;
  c.method = BeltEstimatorConfig::Method::kalman;
  BeltEstimator k(c);
  k.update(0, kResolution, 0.0);
  const auto a = k.update(1000, kResolution, 0.1);
  const auto b = k.update(5000, kResolution, 0.1);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_TRUE(std::isfinite(b.speed));
}

}  // namespace
}  // namespace workcell::control
