#pragma once
// Helpers shared by the vision tests.
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "workcell/vision/camera.hpp"
#include "workcell/vision/image.hpp"
#include "workcell/vision/parts.hpp"
#include "workcell/vision/station.hpp"

namespace workcell::vision::test {

inline const PartsLibrary& library() {
  static const PartsLibrary lib = PartsLibrary::load(PartsLibrary::default_file());
  return lib;
}

inline Outline polygon(std::initializer_list<double> xy) {
  Outline o;
  for (auto it = xy.begin(); it != xy.end(); it += 2) o.vertices.emplace_back(*it, *(it + 1));
  return o;
}

// A pose at the trigger that keeps the part clear of the window's sides and top edge, whatever its
// rotation, with its leading edge somewhere in the first frame.
inline BeltPose random_pose(const Part& part, const CameraConfig& camera, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = part.radius_mm();
  const double lateral_room = camera.window_across_mm / 2 - r - 4;
  return {camera.window_along_mm / 2 - r - 2 - 20 * u(rng), (2 * u(rng) - 1) * lateral_room,
          2 * std::numbers::pi * u(rng)};
}

// Shapes that are not in the library.
inline std::vector<Part> strangers() {
  auto regular = [](int n, double radius, double rx = 1, double ry = 1) {
    Outline o;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      o.vertices.emplace_back(radius * rx * std::cos(a), radius * ry * std::sin(a));
    }
    return o;
  };
  std::vector<Part> s;
  s.emplace_back("triangle", 360, 4, std::vector<Outline>{polygon({0, 0, 80, 0, 30, 70})});
  s.emplace_back("hexagon", 60, 4, std::vector<Outline>{regular(6, 33)});
  s.emplace_back("ellipse", 180, 4, std::vector<Outline>{regular(96, 1, 40, 25)});
  s.emplace_back("cross", 90, 4,
                 std::vector<Outline>{polygon({-11, -35, 11,  -35, 11,  -11, 35,  -11, 35,  11,  11,  11,
                                               11,  35,  -11, 35,  -11, 11,  -35, 11,  -35, -11, -11, -11})});
  s.emplace_back("rectangle-70x46", 180, 4, std::vector<Outline>{polygon({0, 0, 70, 0, 70, 46, 0, 46})});
  s.emplace_back("plain-disc", 360, 6, std::vector<Outline>{Outline::circle({0, 0}, 34)});
  s.emplace_back("u-channel", 360, 4,
                 std::vector<Outline>{polygon({0, 0, 60, 0, 60, 50, 40, 50, 40, 20, 20, 20, 20, 50, 0, 50})});
  s.emplace_back("wide-l", 360, 5, std::vector<Outline>{polygon({0, 0, 70, 0, 70, 22, 22, 22, 22, 50, 0, 50})});
  return s;
}

// 0/1 mask for OpenCV.
inline cv::Mat to_mat(const BinaryImage& image) {
  cv::Mat m(image.height(), image.width(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) m.at<std::uint8_t>(y, x) = image.get(x, y) ? 1 : 0;
  return m;
}

inline void paint_over(BinaryImage& into, const BinaryImage& from) {
  for (int y = 0; y < into.height(); ++y)
    for (int x = 0; x < into.width(); ++x)
      if (from.get(x, y)) into.set(x, y, true);
}

inline double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace workcell::vision::test
