#include "workcell/experiment/thesis_i.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "workcell/vision/drift.hpp"

namespace workcell::experiment {

namespace {

using Vec2 = vision::Vec2;
constexpr double kDeg = std::numbers::pi / 180;

// Table I.1 as printed: the detected (Δx, Δy) for actual drifts of 6, 4, 2, −2, −4, −6 mm, per trial.
constexpr double kPositionDrifts[] = {6, 4, 2, -2, -4, -6};
constexpr double kThesisPosition[3][6][2] = {
    {{7.594, 7.367}, {5.344, 3.330}, {3.000, 1.110}, {-2.625, -3.885}, {-6.844, -6.660}, {-8.719, -9.435}},
    {{7.166, 6.497}, {5.344, 3.330}, {3.000, 1.665}, {-2.625, -3.885}, {-6.844, -6.660}, {-8.719, -9.435}},
    {{7.166, 6.497}, {5.344, 3.330}, {2.531, 1.110}, {-2.625, -3.330}, {-6.844, -7.215}, {-8.719, -9.435}}};
// Table I.2 as printed: detected orientation drift and |error| (deg) for 6, 4, 2, 0, −2, −4, −6°.
constexpr double kOrientationDrifts[] = {6, 4, 2, 0, -2, -4, -6};
constexpr double kThesisOrientation[3][7][2] = {
    {{6.15, 0.15}, {4.31, 0.31}, {2.76, 0.76}, {0.00, 0.00}, {-1.84, 0.16}, {-3.07, 0.93}, {-5.23, 0.77}},
    {{6.46, 0.46}, {4.30, 0.30}, {2.76, 0.76}, {0.00, 0.77}, {-1.54, 0.46}, {-3.69, 0.31}, {-5.23, 0.77}},
    {{6.15, 0.15}, {4.39, 0.39}, {2.45, 0.45}, {0.00, 0.00}, {-1.85, 0.15}, {-3.38, 0.62}, {-5.23, 0.77}}};

struct Bench {
  const vision::Part& part;
  vision::DriftEstimator estimator;
  vision::WristCamera camera;

  // The drift measured with the part at `truth`, the primary pose being `known`, the effector where
  // it stopped (as its joint counters tell).
  vision::DriftEstimate measure(const vision::PlanePose& known, const vision::PlanePose& effector,
                                const vision::PlanePose& truth) {
    camera.take(part, truth, effector, 1);
    return estimator.estimate(known, effector, camera.boundary_points(effector));
  }
};

}  // namespace

Experiment run_thesis_i(const ThesisIOptions& options) {
  const auto library = vision::PartsLibrary::load(vision::PartsLibrary::default_file());
  const vision::Part& part = library.get("rectangle");
  Bench bench{part, vision::DriftEstimator(part, options.camera), vision::WristCamera(options.camera)};
  if (!bench.estimator.plan())
    throw std::invalid_argument("the wrist camera's window cannot hold two of the rectangle's critical points");
  const vision::DriftPlan& plan = *bench.estimator.plan();

  Experiment ex;
  ex.inputs = {vision::PartsLibrary::default_file()};
  ex.id = "thesis-I";
  ex.title = "Thesis appendix I.6: incremental image processing, quasi-static";
  const Vec2 px = options.camera.mm_per_px();
  ex.notes = {
      fmt::format("The library's 80 × 40 mm rectangle under the wrist camera: {} × {} pixels (the MicronEye's "
                  "OpticRAM array) over {:.0f} × {:.0f} mm, {:.2f} × {:.2f} mm a pixel, noise-free; robot and part "
                  "at rest.",
                  options.camera.columns, options.camera.rows, options.camera.field_x_mm, options.camera.field_y_mm,
                  px.x(), px.y()),
      fmt::format("Each trial lays the part at its own seeded pose (seed {} + trial), known as the primary pose; the "
                  "camera is turned to its θ and aimed at M = ({:.1f}, {:.1f}) mm of the part, the robot stopping "
                  "within 0.5 mm and 1° of that (its stop read back from its joints); {} critical points (corners: "
                  "two fitted lines each) are located in the secondary image.",
                  options.seed, plan.calibrating_point_mm.x(), plan.calibrating_point_mm.y(), plan.points.size()),
      "Position drifts are Δx = Δy in the workpiece frame (Δr_θ, I.24), detected likewise; orientation drifts turn "
      "the part about its centroid. Errors are detected − actual.",
      "The thesis's Table I.1 prints −2.884 for the error of −6.844 against −4 in trial 1 (−2.844), and Table I.2 an "
      "error of 0.77 for 0.00 detected at 0° in trial 2; both are shown as printed (docs/errata.md)."};

  Table position{"I.1",
                 "Position drifts (Table I.1)",
                 {"trial", "actual Δx (mm)", "actual Δy (mm)", "thesis Δx", "thesis Δy", "thesis error Δx",
                  "thesis error Δy", "detected Δx", "detected Δy", "error Δx", "error Δy"},
                 {},
                 "Thesis: detected as printed, its errors detected − actual."};
  Table orientation{"I.2",
                    "Orientation drifts (Table I.2)",
                    {"trial", "actual (deg)", "thesis detected", "thesis |error|", "detected", "error"},
                    {},
                    "Thesis: |error| as printed."};
  double sum_x = 0, sum_y = 0, max_position = 0, sum_theta = 0, max_theta = 0;
  int positions = 0, orientations = 0;
  std::vector<std::string> refusals;
  for (int trial = 0; trial < options.trials; ++trial) {
    std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(trial));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const vision::PlanePose known{{400 + 20 * u(rng), 20 * u(rng)}, std::numbers::pi * (1 + u(rng))};
    // The robot stops near the aiming pose, not on it: the image's pixels fall anywhere on the part.
    vision::PlanePose effector = bench.estimator.aiming_effector(known);
    effector.position_mm += 0.5 * Vec2(u(rng), u(rng));
    effector.theta_rad += kDeg * u(rng);
    const int printed = std::min(trial, 2);  // the thesis made three trials
    const Eigen::Rotation2Dd turn(known.theta_rad);
    for (int i = 0; i < 6; ++i) {
      const double d = kPositionDrifts[i];
      const auto e = bench.measure(known, effector, {known.position_mm + turn * Vec2(d, d), known.theta_rad});
      std::vector<Cell> row = {number(trial + 1, 0),
                               number(d, 0),
                               number(d, 0),
                               number(kThesisPosition[printed][i][0], 3),
                               number(kThesisPosition[printed][i][1], 3),
                               number(kThesisPosition[printed][i][0] - d, 3),
                               number(kThesisPosition[printed][i][1] - d, 3)};
      if (e.ok()) {
        const Vec2 err = e.workpiece_translation_mm - Vec2(d, d);
        row.insert(row.end(), {number(e.workpiece_translation_mm.x(), 3), number(e.workpiece_translation_mm.y(), 3),
                               number(err.x(), 3), number(err.y(), 3)});
        sum_x += std::abs(err.x());
        sum_y += std::abs(err.y());
        max_position = std::max({max_position, std::abs(err.x()), std::abs(err.y())});
        ++positions;
      } else {
        refusals.push_back(describe(e.refusal));
        row.insert(row.end(), {text("refused: " + describe(e.refusal)), empty(), empty(), empty()});
      }
      position.rows.push_back(std::move(row));
    }
    for (int i = 0; i < 7; ++i) {
      const double d = kOrientationDrifts[i];
      const auto e = bench.measure(known, effector, {known.position_mm, known.theta_rad + d * kDeg});
      std::vector<Cell> row = {number(trial + 1, 0), number(d, 0), number(kThesisOrientation[printed][i][0], 2),
                               number(kThesisOrientation[printed][i][1], 2)};
      if (e.ok()) {
        const double err = e.rotation_rad / kDeg - d;
        row.insert(row.end(), {number(e.rotation_rad / kDeg, 3), number(err, 3)});
        sum_theta += std::abs(err);
        max_theta = std::max(max_theta, std::abs(err));
        ++orientations;
      } else {
        refusals.push_back(describe(e.refusal));
        row.insert(row.end(), {text("refused: " + describe(e.refusal)), empty()});
      }
      orientation.rows.push_back(std::move(row));
    }
  }
  const double mean_x = positions ? sum_x / positions : NAN;
  const double mean_y = positions ? sum_y / positions : NAN;
  const double mean_theta = orientations ? sum_theta / orientations : NAN;
  position.rows.push_back({text("average |error|"), empty(), empty(), empty(), empty(), number(1.620, 3),
                           number(1.690, 3), empty(), empty(), number(mean_x, 3), number(mean_y, 3)});
  orientation.rows.push_back(
      {text("average |error|"), empty(), empty(), number(0.45, 2), empty(), number(mean_theta, 3)});

  Table summary{"I-summary",
                "Average detection errors (I.6): thesis, aim, here",
                {"drift", "thesis", "aim", "here: average |error|", "here: largest |error|", "measurements refused"},
                {},
                "Position: the mean over Δx and Δy of the average |error|."};
  summary.rows.push_back({text("position (mm)"), number(1.6, 1), number(0.5, 1), number((mean_x + mean_y) / 2, 3),
                          number(max_position, 3), number(static_cast<double>(options.trials * 6 - positions), 0)});
  summary.rows.push_back({text("orientation (deg)"), number(0.45, 2), number(0.2, 1), number(mean_theta, 3),
                          number(max_theta, 3), number(static_cast<double>(options.trials * 7 - orientations), 0)});
  ex.tables = {std::move(summary), std::move(position), std::move(orientation)};
  return ex;
}

}  // namespace workcell::experiment
