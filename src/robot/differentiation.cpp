#include "workcell/robot/differentiation.hpp"

#include <stdexcept>

namespace workcell::robot {

namespace {

void check(std::size_t n, double period) {
  if (n < 2) throw std::invalid_argument("differentiation needs at least two samples");
  if (!(period > 0)) throw std::invalid_argument("differentiation needs a sampling period > 0");
}

// The derivative at k of n samples, `p(i)` the i-th.
template <typename T, typename Sample>
T derivative_at(const Sample& p, std::size_t n, std::size_t k, double period) {
  if (k >= 2 && k + 2 < n) return (p(k - 2) - 8.0 * p(k - 1) + 8.0 * p(k + 1) - p(k + 2)) / (12.0 * period);  // (F.1)
  if (k == 0) return (p(1) - p(0)) / period;  // nothing before the first sample: the forward difference
  return (p(k) - p(k - 1)) / period;          // (F.3)
}

}  // namespace

std::vector<double> derivative(std::span<const double> samples, double period) {
  const std::size_t n = samples.size();
  check(n, period);
  std::vector<double> d(n);
  for (std::size_t k = 0; k < n; ++k)
    d[k] = derivative_at<double>([&](std::size_t i) { return samples[i]; }, n, k, period);
  return d;
}

JointDerivative differentiate_at(std::span<const Joints> positions, std::size_t k, double period) {
  const std::size_t n = positions.size();
  check(n, period);
  const auto velocity = [&](std::size_t i) {
    return derivative_at<Joints>([&](std::size_t j) { return positions[j]; }, n, i, period);
  };
  return {velocity(k), derivative_at<Joints>(velocity, n, k, period)};  // (F.2), (F.4)
}

}  // namespace workcell::robot
