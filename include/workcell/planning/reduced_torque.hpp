#pragma once
// The "reduced torque" discrete control model (thesis 4.3.2): the effector leaves its start A
// horizontally along a quarter ellipse in the vertical plane through A and the virtual
// interception point B′ = B + s·x̂, and reaches B′ moving straight down, with no velocity along
// the belt, at constant speed V_r; then a transition accelerates it along x with a linear velocity
// profile while the part catches up by s (4.51–4.57); then it synchronises as the MT model does.
// The geometry is drawn in docs/reduced_torque.md.
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "workcell/planning/ellipse.hpp"
#include "workcell/planning/path_model.hpp"

namespace workcell::planning {

enum class EllipseSolver {
  exact,       // E in Carlson's form (legendre_e) and a safeguarded root search on (4.29) as it stands
  linearised,  // the thesis's: E linearised on n_s segments, the quadratic (4.37), least residual of (4.32)
};

struct ReducedTorqueConfig {
  double robot_speed = 0.2;  // V_r, m/s
  double lead = 0.01;        // s, m: B′ is this far downstream of the interception point B
  EllipseSolver solver = EllipseSolver::exact;
  int segments = 3;  // n_s, linearised solver
  ControllerTiming timing;
};

// The interception geometry at one sample, relative to the start A.
struct EllipseProblem {
  double c1 = 0.0;          // C1[k] (4.20 with erratum 1): the part's predicted x + s − A.x, m
  double y_mo = 0.0;        // y_m − y_0, m
  double z_mo = 0.0;        // z_m − z_0, m (negative: B′ below A)
  double beta = 0.0;        // angle ∠DIB′ of the current point D, rad (π/2 at A)
  double belt_speed = 0.0;  // v_c[k]
  double robot_speed = 0.0;
};

struct EllipseSolution {
  std::optional<double> x_vo;      // x_v − x_0, m
  std::optional<Refusal> refusal;  // why none
};

// Solves (4.29): a(x_vo)·E(α(x_vo), β) = (V_r/v_c)·(x_vo − C1), written v_c·S − V_r·(x_vo − C1) = 0 so
// a stopped belt (v_c = 0) is still well posed.
EllipseSolution solve_virtual_interception_exact(const EllipseProblem& p);
EllipseSolution solve_virtual_interception_linearised(const EllipseProblem& p, const LinearisedEllipticE& e);
// The left side minus the right side of (4.29), v_c·S − V_r·(x_vo − C1), for checking a solution.
double virtual_interception_residual(const EllipseProblem& p, double x_vo);

class ReducedTorqueModel final : public PathModel {
 public:
  explicit ReducedTorqueModel(const ReducedTorqueConfig& config);
  std::string_view name() const override { return "reduced-torque"; }
  void reset() override;
  PathStep step(const PathInput& in) override;
  std::vector<std::pair<std::string, double>> parameters() const override;

  // Both solvers' x_vo at the first sample of the interception, for the summary.
  struct SolverComparison {
    double exact_x_vo = 0.0, linearised_x_vo = 0.0;
  };
  const std::optional<SolverComparison>& first_solution() const { return first_; }

 private:
  enum class Stage { intercept, transition, synchronise };
  EllipseProblem problem(const PathInput& in) const;
  PathStep intercept(const PathInput& in);
  // The whole samples to the meeting from the last sample's count, when that is cheap and sure.
  std::optional<double> samples_from_last(const EllipseProblem& p) const;
  PathStep transition(const PathInput& in);

  ReducedTorqueConfig config_;
  std::shared_ptr<const LinearisedEllipticE> linearised_;
  Stage stage_ = Stage::intercept;
  std::optional<Vec3> start_;           // A: the command when the interception began
  double beta_ = std::numbers::pi / 2;  // angle of the current command on the ellipse (π/2 at A)
  double velocity_x_ = 0.0;             // transition: the command's x velocity
  std::optional<SolverComparison> first_;
  std::optional<double> last_samples_;  // N at the last sample of the interception
};

}  // namespace workcell::planning
