#pragma once
// The analysis of a whole image and its answers as JSON: what `workcell vision analyze` and
// `vision render` print and the Python module returns (docs/cli.md#units).
#include <nlohmann/json.hpp>

#include <string_view>
#include <vector>

#include "workcell/vision/analysis.hpp"
#include "workcell/vision/image.hpp"

namespace workcell::vision {

// A pixel's size on the belt plane, X,Y in mm, each in [0.001, 1000] (a micrometre to a metre).
// Throws std::invalid_argument naming `option`.
Vec2 checked_pixel_size(const std::vector<double>& mm_per_px, std::string_view option);

// `grey` thresholded (threshold()) and analysed whole with `parts`, in a grid of its own size.
Analysis analyze_grey_image(const GreyImage& grey, Vec2 mm_per_px, int threshold, bool part_is_bright,
                            PartsLibrary parts, const AnalysisConfig& config);

// One part found. theta_deg is its angle in the cell frame (from downstream toward the left), as
// render takes it, for an image laid out as the camera's (docs/vision.md); the rest is in the image
// frame, image_theta_deg among it.
nlohmann::json sighting_json(const Sighting& s);
// {"noise_fraction", "parts": [sighting_json], "refusals": [{"reason", "detail", "image_centroid_mm", "area_mm2"}]}
nlohmann::json analysis_json(const Analysis& analysis);

}  // namespace workcell::vision
