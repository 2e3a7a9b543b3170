#include "workcell/vision/answers.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "workcell/vision/station.hpp"

namespace workcell::vision {

using nlohmann::json;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

json pair(const Vec2& v) { return json::array({v.x(), v.y()}); }

}  // namespace

Vec2 checked_pixel_size(const std::vector<double>& mm_per_px, std::string_view option) {
  // nan, inf and 0 are no size.
  const auto pixel_size = [](double v) { return std::isfinite(v) && v >= 1e-3 && v <= 1e3; };
  if (mm_per_px.size() != 2 || !pixel_size(mm_per_px[0]) || !pixel_size(mm_per_px[1]))
    throw std::invalid_argument(
        fmt::format("{}: expected two numbers X,Y in [0.001, 1000] (mm per pixel along x and y)", option));
  return {mm_per_px[0], mm_per_px[1]};
}

Analysis analyze_grey_image(const GreyImage& grey, Vec2 mm_per_px, int threshold, bool part_is_bright,
                            PartsLibrary parts, const AnalysisConfig& config) {
  const auto image = vision::threshold(grey, threshold, part_is_bright);
  Analyzer analyzer(std::move(parts), {image.width(), image.height(), mm_per_px}, config);
  return analyzer.analyze(image);
}

json sighting_json(const Sighting& s) {
  return {{"identity", s.identity},
          {"confidence", s.confidence},
          {"image_centroid_mm", pair(s.centroid_mm)},
          {"theta_deg", image_to_belt_angle(s.theta_rad, s.symmetry_rad) * kDeg},
          {"image_theta_deg", s.theta_rad * kDeg},
          {"symmetry_deg", s.symmetry_rad * kDeg},
          {"area_mm2", s.area_mm2},
          {"image_principal_axis_deg", s.principal_axis_rad * kDeg},
          {"image_second_moments_mm4", {{"xx", s.moments.xx}, {"xy", s.moments.xy}, {"yy", s.moments.yy}}},
          {"image_bounding_mm", {{"centre", pair(s.bounding.centre_mm)}, {"size", pair(s.bounding.size_mm)}}},
          {"image_circumscribing_mm",
           {{"centre", pair(s.circumscribing.centre_mm)},
            {"size", pair(s.circumscribing.size_mm)},
            {"angle_deg", s.circumscribing.angle_rad * kDeg}}},
          {"rectangle_parameters", s.parameters},
          {"fit_score", std::isfinite(s.fit_score) ? json(s.fit_score) : json(nullptr)}};
}

json analysis_json(const Analysis& analysis) {
  json out{{"noise_fraction", analysis.noise_fraction}, {"parts", json::array()}, {"refusals", json::array()}};
  for (const auto& s : analysis.parts) out["parts"].push_back(sighting_json(s));
  for (const auto& r : analysis.refusals)
    out["refusals"].push_back({{"reason", to_string(r.reason)},
                               {"detail", r.detail},
                               {"image_centroid_mm", pair(r.centroid_mm)},
                               {"area_mm2", r.area_mm2}});
  return out;
}

}  // namespace workcell::vision
