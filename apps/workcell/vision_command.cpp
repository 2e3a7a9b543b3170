// workcell vision analyze IMAGE --mm-per-px X,Y [--threshold T] [--method lut|fit] [--part-is-bright]
// workcell vision render PART --x-mm X --y-mm Y --theta-deg T [--noise P] … --out FILE.pgm
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "workcell/vision/analysis.hpp"
#include "workcell/vision/camera.hpp"
#include "workcell/vision/image.hpp"
#include "workcell/vision/parts.hpp"
#include "workcell/vision/station.hpp"

namespace workcell::cli {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

using nlohmann::json;

json pair(const vision::Vec2& v) { return json::array({v.x(), v.y()}); }

vision::PartsLibrary load_parts(const std::string& file) {
  return vision::PartsLibrary::load(file.empty() ? vision::PartsLibrary::default_file() : std::filesystem::path(file));
}

// theta_deg is the part's angle in the cell frame (from downstream toward the left), as render
// takes it, for an image laid out as the camera's (docs/vision.md); the rest is in the image frame.
json sighting_json(const vision::Sighting& s) {
  return {{"identity", s.identity},
          {"confidence", s.confidence},
          {"centroid_mm", pair(s.centroid_mm)},
          {"theta_deg", vision::image_to_belt_angle(s.theta_rad, s.symmetry_rad) * kDeg},
          {"image_theta_deg", s.theta_rad * kDeg},
          {"symmetry_deg", s.symmetry_rad * kDeg},
          {"area_mm2", s.area_mm2},
          {"principal_axis_deg", s.principal_axis_rad * kDeg},
          {"second_moments_mm4", {{"xx", s.moments.xx}, {"xy", s.moments.xy}, {"yy", s.moments.yy}}},
          {"bounding_mm", {{"centre", pair(s.bounding.centre_mm)}, {"size", pair(s.bounding.size_mm)}}},
          {"circumscribing_mm",
           {{"centre", pair(s.circumscribing.centre_mm)},
            {"size", pair(s.circumscribing.size_mm)},
            {"angle_deg", s.circumscribing.angle_rad * kDeg}}},
          {"rectangle_parameters", s.parameters},
          {"fit_score", std::isfinite(s.fit_score) ? json(s.fit_score) : json(nullptr)}};
}

struct AnalyzeOptions {
  std::string image;
  std::vector<double> mm_per_px;
  int threshold = 128;
  std::string method = "fit";
  bool part_is_bright = false;
  std::string parts;
  double lut_resolution_deg = 5.0;
  int lut_parameters = 4;
};

void run_analyze(const AnalyzeOptions& o) {
  // A pixel on the belt plane is between a micrometre and a metre: nan, inf and 0 are no size.
  const auto pixel_size = [](double v) { return std::isfinite(v) && v >= 1e-3 && v <= 1e3; };
  if (o.mm_per_px.size() != 2 || !pixel_size(o.mm_per_px[0]) || !pixel_size(o.mm_per_px[1]))
    throw std::invalid_argument("--mm-per-px: expected two numbers X,Y in [0.001, 1000] (mm per pixel along x and y)");
  auto parts = load_parts(o.parts);
  const auto image = vision::threshold(vision::read_grey_image(o.image), o.threshold, o.part_is_bright);
  vision::AnalysisConfig config;
  config.method = vision::parse_method(o.method);
  config.lut_resolution_deg = o.lut_resolution_deg;
  config.lut_parameters = o.lut_parameters;
  vision::Analyzer analyzer(std::move(parts), {image.width(), image.height(), {o.mm_per_px[0], o.mm_per_px[1]}},
                            config);
  const auto result = analyzer.analyze(image);
  json out{{"image", o.image},         {"size_px", {image.width(), image.height()}}, {"mm_per_px", o.mm_per_px},
           {"method", o.method},       {"noise_fraction", result.noise_fraction},    {"parts", json::array()},
           {"refusals", json::array()}};
  for (const auto& s : result.parts) out["parts"].push_back(sighting_json(s));
  for (const auto& r : result.refusals)
    out["refusals"].push_back({{"reason", vision::to_string(r.reason)},
                               {"detail", r.detail},
                               {"centroid_mm", pair(r.centroid_mm)},
                               {"area_mm2", r.area_mm2}});
  fmt::print("{}\n", out.dump(2));
}

struct RenderOptions {
  std::string part;
  double x_mm = 0;
  double y_mm = 0;
  double theta_deg = 0;
  double noise = 0;
  double falloff = 0;
  double speed_mm_s = 150;
  double height_mm = 1000;
  int max_frames = 4;
  std::uint64_t seed = 1;
  std::string parts;
  std::string out;
};

void run_render(const RenderOptions& o) {
  vision::StationConfig config;
  config.render.noise_probability = o.noise;
  config.render.edge_falloff = o.falloff;
  config.camera.height_mm = o.height_mm;
  config.camera.max_frames = o.max_frames;
  vision::CameraStation station(config, load_parts(o.parts));
  const auto r = station.observe(o.part, {o.x_mm, o.y_mm, o.theta_deg / kDeg}, o.speed_mm_s, o.seed, true);
  vision::write_pgm(r.image, o.out);
  json out{{"part", o.part},
           {"out", o.out},
           {"frames", r.frames},
           {"size_px", {r.image.width(), r.image.height()}},
           {"mm_per_px", {config.camera.mm_per_px_across(), config.camera.mm_per_px_along()}},
           {"area_fraction", r.area_fraction},
           {"t_it_ms", r.timing.acquisition_ms},
           {"t_if_ms", r.timing.processing_window_ms},
           {"modelled_processing_ms", r.modelled_processing_ms},
           {"parts", json::array()},
           {"refusals", json::array()}};
  for (const auto& s : r.parts)
    out["parts"].push_back({{"identity", s.identity},
                            {"confidence", s.confidence},
                            {"along_mm", s.along_mm},
                            {"lateral_mm", s.lateral_mm},
                            {"theta_deg", s.theta_rad * kDeg},
                            {"symmetry_deg", s.symmetry_rad * kDeg},
                            {"area_mm2", s.area_mm2},
                            {"image", sighting_json(s.image)}});
  for (const auto& f : r.refusals)
    out["refusals"].push_back({{"reason", vision::to_string(f.reason)}, {"detail", f.detail}});
  fmt::print("{}\n", out.dump(2));
}

}  // namespace

void register_vision_command(CLI::App& app) {
  auto* vision = app.add_subcommand("vision", "Primary image processing: analyse part images, render camera frames");
  vision->require_subcommand(1);

  auto a = std::make_shared<AnalyzeOptions>();
  auto* analyze = vision->add_subcommand(
      "analyze", "Find the parts in a PGM or PNG image: centroid, orientation, identity (JSON on stdout)");
  analyze->add_option("IMAGE", a->image, "PGM or PNG image (x along columns, y along rows, origin top-left)")
      ->required();
  analyze->add_option("--mm-per-px", a->mm_per_px, "pixel size X,Y in mm")->required()->delimiter(',');
  analyze->add_option("--threshold", a->threshold, "grey level: darker pixels are part")
      ->default_val(128)
      ->check(CLI::Range(0, 256));
  analyze->add_option("--method", a->method, "orientation method: lut (thesis) or fit (contour fitting)")
      ->default_val("fit")
      ->check(CLI::IsMember({"lut", "fit"}));
  analyze->add_flag("--part-is-bright", a->part_is_bright, "parts are brighter than the belt");
  analyze->add_option("--parts", a->parts, "parts library (default: data/parts.toml)");
  analyze->add_option("--lut-resolution-deg", a->lut_resolution_deg, "look-up table step (1–10°)")->default_val(5.0);
  analyze->add_option("--lut-parameters", a->lut_parameters, "parameters matched (1–6)")->default_val(4);
  analyze->callback([a] { run_analyze(*a); });

  auto r = std::make_shared<RenderOptions>();
  auto* render = vision->add_subcommand(
      "render", "Write the concatenated camera frames of one part passing the camera (PGM), and what the analysis "
                "of them finds (JSON on stdout)");
  render->add_option("PART", r->part, "part name in the parts library")->required();
  render->add_option("--x-mm", r->x_mm, "centroid along the belt from the camera axis at the trigger (downstream +)")
      ->required();
  render->add_option("--y-mm", r->y_mm, "centroid across the belt from its centreline (left of the flow +)")
      ->required();
  render->add_option("--theta-deg", r->theta_deg, "part x axis from downstream toward the left")->required();
  render->add_option("--noise", r->noise, "salt-and-pepper probability per pixel")->default_val(0.0);
  render->add_option("--falloff", r->falloff, "light lost at the belt edges (0–1)")->default_val(0.0);
  render->add_option("--speed-mm-s", r->speed_mm_s, "belt speed during the exposures")->default_val(150.0);
  render->add_option("--height-mm", r->height_mm, "camera height above the belt")->default_val(1000.0);
  render->add_option("--frames", r->max_frames, "most frames to take")->default_val(4);
  render->add_option("--seed", r->seed, "noise seed")->default_val(1);
  render->add_option("--parts", r->parts, "parts library (default: data/parts.toml)");
  render->add_option("--out", r->out, "output PGM file")->required();
  render->callback([r] { run_render(*r); });
}

}  // namespace workcell::cli
