#pragma once
// The camera station: what the simulator calls when the part detector fires. It renders the frames
// the primary camera takes as the part passes (the first at the trigger, one more every window
// length of belt travel until the silhouette is complete or max_frames ran out), analyses them as
// they arrive, and reports the part in the belt frame (camera.hpp) with the modelled time the
// thesis's host would have needed, so the simulation stays deterministic.
//
// Usage:
//   vision::CameraStation station(vision::StationConfig{}, vision::PartsLibrary::load(file));
//   auto r = station.observe("l-bracket", {.along_mm = -30, .lateral_mm = 12, .theta_rad = 0.4},
//                            150.0, seed);
//   if (const auto* s = r.best()) … s->along_mm, s->lateral_mm, s->theta_rad, s->identity …
//   else … r.refusals.front().reason …

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "workcell/vision/analysis.hpp"
#include "workcell/vision/camera.hpp"
#include "workcell/vision/image.hpp"
#include "workcell/vision/parts.hpp"
#include "workcell/vision/render.hpp"

namespace workcell::vision {

// The thesis's host (2.1.2.3): t_pr = per_area_ms · A_s + per_frame_ms per frame, A_s the fraction
// of the frame covered by silhouette (0 … 1); matching a table of E entries on n parameters takes
// E · (match_entry_ms + n · match_parameter_ms), the least-squares fit to Table 2.1.
struct TimingModel {
  double per_frame_ms = 26.2;
  double per_area_ms = 86.0;
  double match_entry_ms = 0.0282;
  double match_parameter_ms = 0.0837;
  // Matching time for a table of `entries` entries on `parameters` parameters.
  double match_ms(int entries, int parameters) const {
    return entries * (match_entry_ms + parameters * match_parameter_ms);
  }
};

struct StationConfig {
  CameraConfig camera;
  RenderConfig render;
  AnalysisConfig analysis;
  TimingModel timing;
  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// A part's pose on the belt at the instant the detector triggers the first frame (belt frame,
// camera.hpp): its centroid at along_mm downstream of the optical axis and lateral_mm to the left of
// the belt centreline, its x axis (parts.hpp) at theta_rad from downstream toward the left.
struct BeltPose {
  double along_mm = 0;
  double lateral_mm = 0;
  double theta_rad = 0;
};

struct StationSighting {
  std::string identity;   // library part name, or "unknown"
  int part_index = -1;    // −1 when unknown
  double confidence = 0;  // 0 … 1
  // Centroid in the belt frame, referred to the belt position at the first frame: the part's
  // BeltPose::along_mm / lateral_mm, as measured (parallax and exposure blur corrected).
  double along_mm = 0;
  double lateral_mm = 0;
  double theta_rad = 0;     // in [0, symmetry_rad)
  double symmetry_rad = 0;  // 2π: no symmetry; π for an unknown shape (principal axis)
  double area_mm2 = 0;      // of the top face
  Sighting image;           // the same in image coordinates, with moments, rectangles, P1 … P6
};

struct StationRefusal {
  RefusalReason reason;
  std::string detail;
};

struct StationResult {
  std::vector<StationSighting> parts;
  std::vector<StationRefusal> refusals;
  int frames = 0;                     // frames taken
  std::vector<double> area_fraction;  // A_s of each frame
  FrameTiming timing;                 // t_it and t_if at this belt speed
  double modelled_processing_ms = 0;  // Σ t_pr over the frames + matching
  // From the first trigger until the result is ready: frame k arrives at k·l_f/v_c + t_it, is
  // processed when the previous one is done, and matching follows the last.
  double modelled_ready_ms = 0;
  double measured_analysis_ms = 0;  // wall clock here; not deterministic, for benchmarks only
  BinaryImage image;                // the concatenated frames, when asked for

  // The accepted part with the highest confidence, or nullptr when every blob was refused.
  const StationSighting* best() const;
};

class CameraStation {
 public:
  // Set-up phase (contour models, look-up tables). Throws std::invalid_argument for a bad config.
  CameraStation(StationConfig config, PartsLibrary library);

  const StationConfig& config() const { return config_; }
  const PartsLibrary& library() const { return analyzer_.library(); }

  // Renders and analyses the frames of one part passing the camera at belt_speed_mm_s (> 0); `seed`
  // drives the noise. Throws std::invalid_argument for an unknown part, a non-positive speed or a
  // non-finite pose.
  StationResult observe(std::string_view part, const BeltPose& at_trigger, double belt_speed_mm_s, std::uint64_t seed,
                        bool keep_image = false);
  StationResult observe(std::size_t part_index, const BeltPose& at_trigger, double belt_speed_mm_s, std::uint64_t seed,
                        bool keep_image = false);
  // The same for any part, in the library or not (a stranger on the belt).
  StationResult observe(const Part& part, const BeltPose& at_trigger, double belt_speed_mm_s, std::uint64_t seed,
                        bool keep_image = false);

 private:
  StationConfig config_;
  Analyzer analyzer_;
  Renderer renderer_;
  BinaryImage frame_;
};

}  // namespace workcell::vision
