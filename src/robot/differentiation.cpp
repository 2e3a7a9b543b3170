#include "workcell/robot/differentiation.hpp"

#include <stdexcept>

namespace workcell::robot {

namespace {

template <typename T>
std::vector<T> derivative_of(std::span<const T> p, double period) {
  const std::size_t n = p.size();
  if (n < 2) throw std::invalid_argument("differentiation needs at least two samples");
  if (!(period > 0)) throw std::invalid_argument("differentiation needs a sampling period > 0");
  std::vector<T> d(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k >= 2 && k + 2 < n)
      d[k] = (p[k - 2] - 8.0 * p[k - 1] + 8.0 * p[k + 1] - p[k + 2]) / (12.0 * period);  // (F.1)
    else if (k == 0)
      d[k] = (p[1] - p[0]) / period;  // nothing before the first sample: the forward difference
    else
      d[k] = (p[k] - p[k - 1]) / period;  // (F.3)
  }
  return d;
}

}  // namespace

JointDerivatives differentiate(std::span<const Joints> positions, double period) {
  JointDerivatives out;
  out.velocity = derivative_of(positions, period);
  out.acceleration = derivative_of(std::span<const Joints>(out.velocity), period);  // (F.2), (F.4)
  return out;
}

std::vector<double> derivative(std::span<const double> samples, double period) {
  return derivative_of(samples, period);
}

}  // namespace workcell::robot
