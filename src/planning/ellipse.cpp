#include "workcell/planning/ellipse.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace workcell::planning {

namespace {
constexpr double kHalfPi = std::numbers::pi / 2;
constexpr double kDeg = std::numbers::pi / 180;
// Duplication stops when the arguments agree to within (3r)^(1/6)·|A| for R_F and (r/4)^(1/6)·|A|
// for R_D, r = 2⁻⁵³: the truncated series is then exact to r (Carlson 1995, eqs. 2.2 and 2.8).
constexpr double kRfScale = 380.0;  // (3·2⁻⁵³)^(−1/6) = 379.8, rounded up
constexpr double kRdScale = 575.0;  // (2⁻⁵³/4)^(−1/6) = 574.7, rounded up
}  // namespace

namespace {

// R_F's and R_D's duplication (DLMF 19.26.18) moves x, y and z alike; only the means, the sums and
// the stopping rules differ. One loop serves both: R_F's terms are read off when its own rule
// stops it, R_D's when its (later) rule does, so each is bit for bit what it would be alone, for
// one set of square roots instead of two.
struct CarlsonPair {
  double rf, rd;
};

template <bool kWantRf, bool kWantRd>
CarlsonPair carlson(double x, double y, double z) {
  const double f0 = (x + y + z) / 3, d0 = (x + y + 3 * z) / 5;
  double fa = f0, da = d0, scale = 1.0, sum = 0.0;
  const double qf = kRfScale * std::max({std::abs(f0 - x), std::abs(f0 - y), std::abs(f0 - z)});
  const double qd = kRdScale * std::max({std::abs(d0 - x), std::abs(d0 - y), std::abs(d0 - z)});
  const double x0 = x, y0 = y;
  bool rf_open = kWantRf, rd_open = kWantRd;
  CarlsonPair out{0.0, 0.0};
  for (;;) {
    if (rf_open && qf * scale < std::abs(fa)) {
      const double X = (f0 - x0) * scale / fa, Y = (f0 - y0) * scale / fa, Z = -(X + Y);
      const double e2 = X * Y - Z * Z, e3 = X * Y * Z;
      out.rf = (1 - e2 / 10 + e3 / 14 + e2 * e2 / 24 - 3 * e2 * e3 / 44) / std::sqrt(fa);
      rf_open = false;
    }
    if (rd_open && qd * scale < std::abs(da)) {
      const double X = (d0 - x0) * scale / da, Y = (d0 - y0) * scale / da, Z = -(X + Y) / 3;
      const double xy = X * Y, z2 = Z * Z;
      const double e2 = xy - 6 * z2, e3 = (3 * xy - 8 * z2) * Z, e4 = 3 * (xy - z2) * z2, e5 = xy * z2 * Z;
      const double series = 1 - 3 * e2 / 14 + e3 / 6 + 9 * e2 * e2 / 88 - 3 * e4 / 22 - 9 * e2 * e3 / 52 + 3 * e5 / 26;
      out.rd = scale * series / (da * std::sqrt(da)) + 3 * sum;
      rd_open = false;
    }
    if (!rf_open && !rd_open) return out;
    const double sx = std::sqrt(x), sy = std::sqrt(y), sz = std::sqrt(z);
    const double lambda = sx * sy + sx * sz + sy * sz;
    if (rd_open) sum += scale / (sz * (z + lambda));
    x = (x + lambda) / 4;
    y = (y + lambda) / 4;
    z = (z + lambda) / 4;
    fa = (fa + lambda) / 4;
    da = (da + lambda) / 4;
    scale /= 4;
  }
}

}  // namespace

double carlson_rf(double x, double y, double z) { return carlson<true, false>(x, y, z).rf; }

double carlson_rd(double x, double y, double z) { return carlson<false, true>(x, y, z).rd; }

double legendre_e(double k, double phi) {
  const double s = std::sin(phi), c = std::cos(phi), k2 = k * k;
  // k = 1: E = sin φ; both R_F and R_D diverge at φ = π/2 there, their difference does not.
  if (k2 >= 1.0) return s;
  const double y = 1 - k2 * s * s;
  const auto r = carlson<true, true>(c * c, y, 1.0);
  return s * r.rf - k2 * s * s * s / 3 * r.rd;
}

double legendre_e(double k) {
  const double k2 = k * k;
  if (k2 >= 1.0) return 1.0;
  const auto r = carlson<true, true>(0.0, 1 - k2, 1.0);
  return r.rf - k2 / 3 * r.rd;
}

double thesis_elliptic_e(double alpha, double phi) {
  alpha = std::clamp(alpha, 0.0, 1.0);
  return legendre_e(alpha) - legendre_e(alpha, kHalfPi - phi);
}

EllipseArc::EllipseArc(double a, double b) : a_(a), b_(b) {
  if (a >= b) {
    if (a == 0.0) return;
    k_ = std::clamp(std::sqrt(std::max(0.0, 1.0 - (b * b) / (a * a))), 0.0, 1.0);
    complete_ = legendre_e(k_);
  } else {
    k_ = std::sqrt(1.0 - (a * a) / (b * b));
  }
}

double EllipseArc::at(double beta) const {
  // a ≥ b: a·E(α, β) in the thesis's form (thesis_elliptic_e).
  if (a_ >= b_) return a_ == 0.0 ? 0.0 : a_ * (complete_ - legendre_e(k_, kHalfPi - beta));
  // Vertical major axis: ∫₀^β √(b² − (b² − a²) sin² t) dt = b·E(β | k').
  return b_ * legendre_e(k_, beta);
}

double EllipseArc::angle_for(double s) const { return angle_for(s, kHalfPi * s / std::max(total(), 1e-300)); }

double EllipseArc::angle_for(double s, double guess) const {
  const double total = this->total();
  if (s <= 0.0) return 0.0;
  if (s >= total) return kHalfPi;
  // S is increasing and convex-concave at worst; Newton with a bisection safeguard.
  double lo = 0.0, hi = kHalfPi, beta = std::clamp(guess, 0.0, kHalfPi);
  for (int i = 0; i < 60; ++i) {
    const double f = at(beta) - s;
    if (std::abs(f) <= 1e-15 * std::max(total, 1e-12)) break;
    (f > 0 ? hi : lo) = beta;
    const double rate = ellipse_arc_rate(a_, b_, beta);
    double next = rate > 0 ? beta - f / rate : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    beta = next;
  }
  return beta;
}

double ellipse_arc(double a, double b, double beta) { return EllipseArc(a, b).at(beta); }

double ellipse_angle_for_arc(double a, double b, double s) { return EllipseArc(a, b).angle_for(s); }

LinearisedEllipticE::LinearisedEllipticE(int segments) {
  if (segments < 1) throw std::invalid_argument("the linearised elliptic integral needs at least one segment");
  // Table 4.1's groups; its printed ranges leave 5° gaps between segments, split here in the middle.
  static const std::vector<std::vector<double>> thesis = {
      {0, 90}, {0, 52.5, 90}, {0, 22.5, 72.5, 90}, {0, 22.5, 52.5, 82.5, 90}};
  if (segments <= 4) {
    for (double d : thesis[static_cast<std::size_t>(segments - 1)]) bounds_.push_back(d * kDeg);
  } else {
    for (int i = 0; i <= segments; ++i) bounds_.push_back(kHalfPi * i / segments);
  }
  table_.resize(91);
  constexpr int samples = 64;
  for (int deg = 0; deg <= 90; ++deg) {
    const double phi = deg * kDeg;
    for (int seg = 0; seg < this->segments(); ++seg) {
      // Least squares of E against α over samples equally spaced in θ across the segment.
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (int j = 0; j <= samples; ++j) {
        const double theta = bounds_[seg] + (bounds_[seg + 1] - bounds_[seg]) * j / samples;
        const double alpha = std::sin(theta), e = thesis_elliptic_e(alpha, phi);
        sx += alpha;
        sy += e;
        sxx += alpha * alpha;
        sxy += alpha * e;
      }
      const double n = samples + 1;
      const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
      table_[deg].push_back({slope, (sy - slope * sx) / n});
    }
  }
}

LinearisedEllipticE::Line LinearisedEllipticE::line(int segment, double phi) const {
  const double d = std::clamp(phi / kDeg, 0.0, 90.0);
  const auto i = std::min(static_cast<std::size_t>(d), std::size_t{89});
  const double f = d - static_cast<double>(i);
  const auto& l0 = table_[i][static_cast<std::size_t>(segment)];
  const auto& l1 = table_[i + 1][static_cast<std::size_t>(segment)];
  return {l0.slope + f * (l1.slope - l0.slope), l0.intercept + f * (l1.intercept - l0.intercept)};
}

int LinearisedEllipticE::segment_of(double alpha) const {
  const double theta = std::asin(std::clamp(alpha, 0.0, 1.0));
  for (int s = 0; s < segments() - 1; ++s)
    if (theta < bounds_[static_cast<std::size_t>(s) + 1]) return s;
  return segments() - 1;
}

double LinearisedEllipticE::value(double alpha, double phi) const {
  const auto l = line(segment_of(alpha), phi);
  return l.slope * alpha + l.intercept;
}

std::vector<double> LinearisedEllipticE::rms_relative_error(double phi) const {
  std::vector<double> out;
  constexpr int samples = 200;
  for (int seg = 0; seg < segments(); ++seg) {
    const auto l = line(seg, phi);
    double sum = 0;
    for (int j = 0; j <= samples; ++j) {
      const double theta = bounds_[seg] + (bounds_[seg + 1] - bounds_[seg]) * j / samples;
      const double alpha = std::sin(theta), e = thesis_elliptic_e(alpha, phi);
      const double rel = (l.slope * alpha + l.intercept - e) / e;
      sum += rel * rel;
    }
    out.push_back(std::sqrt(sum / (samples + 1)));
  }
  return out;
}

}  // namespace workcell::planning
