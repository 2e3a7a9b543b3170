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
#include "workcell/vision/answers.hpp"
#include "workcell/vision/camera.hpp"
#include "workcell/vision/image.hpp"
#include "workcell/vision/parts.hpp"
#include "workcell/vision/station.hpp"

namespace workcell::cli {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

using nlohmann::json;

vision::PartsLibrary load_parts(const std::string& file) {
  return vision::PartsLibrary::load(file.empty() ? vision::PartsLibrary::default_file() : std::filesystem::path(file));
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
  const auto mm_per_px = vision::checked_pixel_size(o.mm_per_px, "--mm-per-px");
  auto parts = load_parts(o.parts);
  const auto grey = vision::read_grey_image(o.image);
  vision::AnalysisConfig config;
  config.method = vision::parse_method(o.method);
  config.lut_resolution_deg = o.lut_resolution_deg;
  config.lut_parameters = o.lut_parameters;
  const auto result =
      vision::analyze_grey_image(grey, mm_per_px, o.threshold, o.part_is_bright, std::move(parts), config);
  json out = vision::analysis_json(result);
  out.update(
      {{"image", o.image}, {"size_px", {grey.width, grey.height}}, {"mm_per_px", o.mm_per_px}, {"method", o.method}});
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
                            {"image", vision::sighting_json(s.image)}});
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
