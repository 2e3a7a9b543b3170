#include "workcell/vision/render.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace workcell::vision {

void RenderConfig::validate() const {
  auto fail = [](const char* field, const char* why) {
    throw std::invalid_argument(fmt::format("render {}: {}", field, why));
  };
  if (supersample < 1 || supersample > 64) fail("supersample", "must be in [1, 64]");
  if (blur_samples < 1 || blur_samples > 64) fail("blur_samples", "must be in [1, 64]");
  if (!(threshold > 0 && threshold < 1)) fail("threshold", "must be in (0, 1)");
  if (!(edge_falloff >= 0 && edge_falloff <= 1)) fail("edge_falloff", "must be in [0, 1]");
  if (!(noise_probability >= 0 && noise_probability <= 0.5)) fail("noise_probability", "must be in [0, 0.5]");
  if (!(part_reflectance >= 0 && part_reflectance <= 1)) fail("part_reflectance", "must be in [0, 1]");
}

Placement image_placement(const Vec2& position_mm, double theta_rad, const Vec2& mm_per_px, double magnification) {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  Eigen::Matrix2d rotate_mirror;  // R(theta) · diag(1, −1)
  rotate_mirror << c, s, s, -c;
  const Eigen::Matrix2d to_px = mm_per_px.cwiseInverse().asDiagonal();
  Placement p;
  p.linear = to_px * rotate_mirror * magnification;
  p.offset = to_px * position_mm;
  return p;
}

Renderer::Renderer(RenderConfig config) : config_(config) { config_.validate(); }

void Renderer::render(const Part& part, const Placement& placement, std::uint64_t seed, BinaryImage& image) {
  const int width = image.width();
  const int height = image.height();
  const auto& regions = part.regions();

  edges_.clear();
  double ymin = INFINITY;
  double ymax = -INFINITY;
  for (int r = 0; r < static_cast<int>(regions.size()); ++r) {
    const auto& v = regions[r].vertices;
    for (std::size_t i = 0; i < v.size(); ++i) {
      Vec2 a = placement.linear * v[i] + placement.offset;
      Vec2 b = placement.linear * v[(i + 1) % v.size()] + placement.offset;
      if (a.y() == b.y()) continue;  // a horizontal edge never crosses a sample line
      if (a.y() > b.y()) std::swap(a, b);
      edges_.push_back({a.y(), b.y(), a.x(), (b.x() - a.x()) / (b.y() - a.y()), r});
      ymin = std::min(ymin, a.y());
      ymax = std::max(ymax, b.y());
    }
  }
  const Vec2 blur = placement.blur_px;
  ymin += std::min(0.0, blur.y());
  ymax += std::max(0.0, blur.y());

  light_.resize(static_cast<std::size_t>(width));
  for (int c = 0; c < width; ++c) {
    const double off = (c + 0.5 - width / 2.0) / (width / 2.0);
    light_[c] = 1.0 - config_.edge_falloff * off * off;
  }
  const double dark = 1.0 - config_.part_reflectance;
  const double threshold = config_.threshold;
  auto inside = [&](std::uint32_t mask) {
    bool in = false;
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const bool bit = (mask >> r) & 1u;
      in = regions[r].cut ? in && !bit : in || bit;
    }
    return in;
  };

  const int subrows = config_.supersample;
  const int instants = config_.blur_samples;
  const double weight = 1.0 / (subrows * instants);
  coverage_.resize(static_cast<std::size_t>(width));
  const int words = image.words_per_row();
  for (int y = 0; y < height; ++y) {
    std::fill(coverage_.begin(), coverage_.end(), 0.0);
    if (y + 1 > ymin && y < ymax) {
      for (int s = 0; s < subrows; ++s) {
        for (int j = 0; j < instants; ++j) {
          const double tau = instants == 1 ? 0.0 : (j + 0.5) / instants;
          const double line = y + (s + 0.5) / subrows - tau * blur.y();
          const double shift = tau * blur.x();
          crossings_.clear();
          for (const auto& e : edges_)
            if (line >= e.y0 && line < e.y1) crossings_.push_back({e.x0 + (line - e.y0) * e.dxdy + shift, e.region});
          std::sort(crossings_.begin(), crossings_.end(),
                    [](const Crossing& a, const Crossing& b) { return a.x < b.x; });
          std::uint32_t mask = 0;
          for (std::size_t k = 0; k + 1 < crossings_.size(); ++k) {
            mask ^= std::uint32_t{1} << crossings_[k].region;
            if (!inside(mask)) continue;
            const double x0 = std::clamp(crossings_[k].x, 0.0, static_cast<double>(width));
            const double x1 = std::clamp(crossings_[k + 1].x, 0.0, static_cast<double>(width));
            if (x1 <= x0) continue;
            const int c0 = static_cast<int>(x0);
            const int c1 = std::min(static_cast<int>(x1), width - 1);
            if (c0 == c1) {
              coverage_[c0] += weight * (x1 - x0);
              continue;
            }
            coverage_[c0] += weight * (c0 + 1 - x0);
            for (int c = c0 + 1; c < c1; ++c) coverage_[c] += weight;
            coverage_[c1] += weight * (x1 - c1);
          }
        }
      }
    }
    std::uint64_t* row = image.row(y);
    std::fill(row, row + words, 0);
    for (int c = 0; c < width; ++c)
      if (light_[c] * (1.0 - dark * coverage_[c]) < threshold) row[c >> 6] |= std::uint64_t{1} << (c & 63);
  }

  if (config_.noise_probability > 0) {
    std::mt19937_64 rng(seed);
    std::geometric_distribution<long> gap(config_.noise_probability);
    const long pixels = static_cast<long>(width) * height;
    for (long i = gap(rng); i < pixels; i += 1 + gap(rng)) {
      const int x = static_cast<int>(i % width);
      const int y = static_cast<int>(i / width);
      image.set(x, y, !image.get(x, y));
    }
  }
}

}  // namespace workcell::vision
