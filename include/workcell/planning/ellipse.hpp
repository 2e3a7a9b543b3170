#pragma once
// Arc lengths of the reduced-torque model's elliptical path (4.3.2, appendix E), and the thesis's
// piecewise-linear approximation of the elliptic integral E(α, φ) (4.31, Table 4.1).
//
// The path is a quarter ellipse q(β) = I + a·cos β·ĥ + b·sin β·ẑ: β = 90° at the start A (the
// vertex on the vertical axis through the centre I) and β = 0 at the virtual interception point B′
// (the vertex on the horizontal axis). The arc from B′ to the point at angle β is
//   S(β) = ∫₀^β √(a² sin² t + b² cos² t) dt = a·E(α, β), α² = 1 − b²/a²   (E.1 with its square root)
// where E(α, φ) = ∫₀^φ √(1 − α² cos² t) dt is the thesis's form; in Legendre's form it is
// E(α) − E(π/2 − φ | α), which is how it is computed: from Carlson's symmetric integrals, in
// double precision: within 7 units in the last place (std::ellint_2 is off by up to 2,300, 3e-13
// relative, near k = 1), in four fifths of its time (bench_path, BM_LegendreE_*).
#include <cmath>
#include <vector>

namespace workcell::planning {

// Carlson's symmetric elliptic integrals R_F(x, y, z) and R_D(x, y, z) (DLMF 19.16.1, 19.16.5),
// x, y, z ≥ 0 with at most one of them zero (R_D: z > 0), by duplication (Carlson 1995, DLMF 19.36.1).
double carlson_rf(double x, double y, double z);
double carlson_rd(double x, double y, double z);
// Legendre's incomplete integral of the second kind E(φ | k) = ∫₀^φ √(1 − k² sin² t) dt, 0 ≤ φ ≤ π/2,
// 0 ≤ k ≤ 1, and the complete one E(k) = E(π/2 | k).
double legendre_e(double k, double phi);
double legendre_e(double k);

// The thesis's E(α, φ), 0 ≤ α ≤ 1, 0 ≤ φ ≤ π/2.
double thesis_elliptic_e(double alpha, double phi);
// S(β) of one quarter ellipse, semi-axes a, b ≥ 0 (a < b included: then its major axis is
// vertical), with the complete integral computed once for all the arcs asked of it.
class EllipseArc {
 public:
  EllipseArc(double a, double b);
  double at(double beta) const;                  // S(β)
  double total() const { return at(kQuarter); }  // S(π/2)
  // The angle β at which S(β) = s (0 ≤ s ≤ S(π/2)); Newton from a guess (by default S taken as
  // proportional to β), safeguarded by bisection.
  double angle_for(double s) const;
  double angle_for(double s, double guess) const;

 private:
  static constexpr double kQuarter = 1.57079632679489661923;  // π/2
  double a_, b_;
  double k_ = 0.0;         // the modulus of the integral on the major axis
  double complete_ = 0.0;  // E(k), for a ≥ b
};
// The same for one arc: S(β), and the β where S(β) = s.
double ellipse_arc(double a, double b, double beta);
double ellipse_angle_for_arc(double a, double b, double s);
// dS/dβ.
inline double ellipse_arc_rate(double a, double b, double beta);

// E(α, φ) ≈ m_i(φ)·α + c_i(φ) on segments of α (4.31), each a least-squares line. Segment
// boundaries are given, as in Table 4.1, as modular angles θ (α = sin θ); the fit's variable is α
// itself, which is what makes (4.32) reducible to a quadratic. Lines are fitted on a 1° grid of φ
// and interpolated linearly in φ, as the thesis interpolated Jahnke and Emde's table.
class LinearisedEllipticE {
 public:
  // `segments` ≥ 1; for 1 to 4 the boundaries are Table 4.1's, beyond that equal steps of θ.
  explicit LinearisedEllipticE(int segments);
  int segments() const { return static_cast<int>(bounds_.size()) - 1; }
  struct Line {
    double slope;      // m_i(φ)
    double intercept;  // c_i(φ)
  };
  Line line(int segment, double phi) const;
  int segment_of(double alpha) const;
  double value(double alpha, double phi) const;  // the piecewise-linear E
  // Segment boundaries as modular angles, rad (segments() + 1 values from 0 to π/2).
  const std::vector<double>& bounds() const { return bounds_; }
  // RMS of (approximation − E)/E over each segment at φ, in the manner of Table 4.1.
  std::vector<double> rms_relative_error(double phi) const;

 private:
  std::vector<double> bounds_;            // θ boundaries
  std::vector<std::vector<Line>> table_;  // [φ degree 0..90][segment]
};

inline double ellipse_arc_rate(double a, double b, double beta) {
  const double s = std::sin(beta), c = std::cos(beta);
  return std::sqrt(a * a * s * s + b * b * c * c);
}

}  // namespace workcell::planning
