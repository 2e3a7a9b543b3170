#include "workcell/vision/station.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace workcell::vision {

void StationConfig::validate() const {
  camera.validate();
  render.validate();
  analysis.validate();
  if (!(timing.per_frame_ms >= 0 && timing.per_area_ms >= 0 && timing.match_entry_ms >= 0 &&
        timing.match_parameter_ms >= 0))
    throw std::invalid_argument("timing model coefficients must not be negative");
}

const StationSighting* StationResult::best() const {
  // A named part beats an unknown shape; then the more confident wins.
  auto rank = [](const StationSighting& s) { return std::pair(s.part_index >= 0, s.confidence); };
  const auto it = std::max_element(parts.begin(), parts.end(), [&](const StationSighting& a, const StationSighting& b) {
    return rank(a) < rank(b);
  });
  return it == parts.end() ? nullptr : &*it;
}

namespace {

StationConfig validated(StationConfig c) {
  c.validate();
  return c;
}

ImageGeometry geometry_of(const CameraConfig& c) {
  return {c.columns, c.rows, Vec2(c.mm_per_px_across(), c.mm_per_px_along())};
}

}  // namespace

CameraStation::CameraStation(StationConfig config, PartsLibrary library)
    : config_(validated(config)),
      analyzer_(std::move(library), geometry_of(config_.camera), config_.analysis, config_.camera.height_mm),
      renderer_(config_.render),
      frame_(config_.camera.columns, config_.camera.rows) {}

StationResult CameraStation::observe(std::string_view part, const BeltPose& at_trigger, double belt_speed_mm_s,
                                     std::uint64_t seed, bool keep_image) {
  return observe(library().index_of(part), at_trigger, belt_speed_mm_s, seed, keep_image);
}

StationResult CameraStation::observe(std::size_t part_index, const BeltPose& at_trigger, double belt_speed_mm_s,
                                     std::uint64_t seed, bool keep_image) {
  if (part_index >= library().parts().size())
    throw std::invalid_argument(fmt::format("part index {} is not in the library", part_index));
  return observe(library().parts()[part_index], at_trigger, belt_speed_mm_s, seed, keep_image);
}

StationResult CameraStation::observe(const Part& part, const BeltPose& at_trigger, double belt_speed_mm_s,
                                     std::uint64_t seed, bool keep_image) {
  if (!(belt_speed_mm_s > 0) || !std::isfinite(belt_speed_mm_s))
    throw std::invalid_argument(fmt::format("belt speed must be positive, got {} mm/s", belt_speed_mm_s));
  if (!std::isfinite(at_trigger.along_mm) || !std::isfinite(at_trigger.lateral_mm) ||
      !std::isfinite(at_trigger.theta_rad))
    throw std::invalid_argument("the part's pose must be finite");
  const CameraConfig& cam = config_.camera;
  const double k = cam.magnification(part.thickness_mm());
  if (!(k > 0)) throw std::invalid_argument(fmt::format("part '{}' is thicker than the camera is high", part.name()));
  const double sx = cam.mm_per_px_across();
  const double sy = cam.mm_per_px_along();
  const double pitch = cam.window_along_mm;
  const double blur_mm = belt_speed_mm_s * cam.exposure_ms / 1000.0;  // belt travel during one exposure

  // Part frame → pixels of frame f: belt (u, v) = pose + R(θ)·p; its top face projects magnified by
  // k about the frame's optical axis; columns grow toward −v and rows toward −u (camera.hpp).
  const double c = std::cos(at_trigger.theta_rad);
  const double s = std::sin(at_trigger.theta_rad);
  Eigen::Matrix2d belt_to_px;
  belt_to_px << 0, -1 / sx, -1 / sy, 0;
  Eigen::Matrix2d rotation;
  rotation << c, -s, s, c;
  Placement placement;
  placement.linear = belt_to_px * rotation * k;
  placement.blur_px = Vec2(0, -k * blur_mm / sy);

  StationResult result;
  result.timing = frame_timing(cam, belt_speed_mm_s);
  const double min_pixels = config_.analysis.min_blob_area_mm2 / (sx * sy);
  const double frame_pixels = static_cast<double>(cam.columns) * cam.rows;
  double measured_s = 0;
  auto timed = [&measured_s](auto&& work) {
    const auto t0 = std::chrono::steady_clock::now();
    work();
    measured_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  analyzer_.begin();
  bool seen = false;
  bool open = false;
  for (int f = 0; f < cam.max_frames; ++f) {
    placement.offset = Vec2((cam.window_across_mm / 2 - k * (at_trigger.lateral_mm - cam.axis_lateral_mm)) / sx,
                            (pitch / 2 - k * (at_trigger.along_mm + f * pitch)) / sy);
    renderer_.render(part, placement, seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(f), frame_);
    const int count = frame_.count(0, frame_.height());
    result.area_fraction.push_back(count / frame_pixels);
    timed([&] { analyzer_.add(frame_); });
    if (keep_image) result.image.append(frame_);
    ++result.frames;
    seen = seen || count >= min_pixels;
    open = static_cast<double>(analyzer_.largest_open_blob()) >= min_pixels;
    if (seen && !open) break;
  }
  Analysis analysis;
  timed([&] { analysis = analyzer_.finish(open); });
  result.measured_analysis_ms = measured_s * 1000.0;

  // The thesis's table for a part spans its symmetry period; an unknown shape is matched, at worst,
  // against the largest table in the library.
  const double resolution = config_.analysis.lut_resolution_deg * std::numbers::pi / 180;
  auto table_entries = [&](const Part& p) { return static_cast<int>(std::ceil(p.symmetry_rad() / resolution - 1e-9)); };
  int largest_table = 0;
  for (const auto& p : library().parts()) largest_table = std::max(largest_table, table_entries(p));
  int match_entries = 0;
  for (auto& sighting : analysis.parts) {
    StationSighting out;
    const bool known = sighting.part_index >= 0;
    const auto index = static_cast<std::size_t>(sighting.part_index);
    const double q = known ? 1.0 / analyzer_.magnification(index) : 1.0;
    // Pixels of frame f were magnified about that frame's axis, which lay f pitches upstream.
    double mean_frame = 0;
    for (int f = 0; f < kMaxFrames; ++f)
      mean_frame += f * static_cast<double>(sighting.blob.frame_pixels[f]) / static_cast<double>(sighting.blob.sums.n);
    const Vec2 belt = cam.image_to_belt(sighting.centroid_mm);
    out.along_mm = q * belt.x() + pitch * (q - 1) * mean_frame - blur_mm / 2;  // mid-exposure → trigger
    out.lateral_mm = cam.axis_lateral_mm + q * (belt.y() - cam.axis_lateral_mm);
    out.area_mm2 = sighting.area_mm2 * q * q;
    out.symmetry_rad = sighting.symmetry_rad;
    out.theta_rad = image_to_belt_angle(sighting.theta_rad, sighting.symmetry_rad);
    out.identity = sighting.identity;
    out.part_index = sighting.part_index;
    out.confidence = sighting.confidence;
    match_entries += known ? table_entries(library().parts()[index]) : largest_table;
    out.image = std::move(sighting);
    result.parts.push_back(std::move(out));
  }
  for (auto& r : analysis.refusals) result.refusals.push_back({r.reason, std::move(r.detail)});

  // The thesis's host: frames are processed one after another as they arrive, then matched.
  const TimingModel& tm = config_.timing;
  const double frame_period_ms = pitch / belt_speed_mm_s * 1000.0;
  double done = 0;
  for (int f = 0; f < result.frames; ++f) {
    const double t_pr = tm.per_area_ms * result.area_fraction[f] + tm.per_frame_ms;
    result.modelled_processing_ms += t_pr;
    done = std::max(done, f * frame_period_ms + result.timing.acquisition_ms) + t_pr;
  }
  const double match = tm.match_ms(match_entries, config_.analysis.lut_parameters);
  result.modelled_processing_ms += match;
  result.modelled_ready_ms = done + match;
  return result;
}

}  // namespace workcell::vision
