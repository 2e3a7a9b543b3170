#pragma once
// Analysis of a binary image, fed frame by frame: blobs and their moments accumulate as the frames
// arrive (blobs.hpp); when the last frame is in, each blob is either refused with a reason or
// reported as a part with its centroid (first moments, thesis 2.1.2.2), second moments, bounding and
// circumscribing rectangles, identity among the library parts (or "unknown") with a confidence, and
// orientation by the selected method (orientation.hpp).
//
// All results are in image coordinates on the image plane (mm; x right, y down, origin at the top-
// left corner of the top-left pixel; angles from +x toward +y). camera.hpp relates them to the belt.
//
// Identity: the parts whose area (magnified by the parallax of their top face) is within the area
// tolerance of the silhouette's are fitted by contour fitting; the best fit names the part unless its
// score exceeds `unknown_score` or too few edge samples fit. The confidence is the posterior of the
// winner among every fitted candidate and an "unknown" alternative scoring `unknown_score`, with
// likelihoods exp(−N·score/2) for N a quarter of the edge samples (neighbours along an edge err alike).

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "workcell/vision/blobs.hpp"
#include "workcell/vision/orientation.hpp"
#include "workcell/vision/parts.hpp"

namespace workcell::vision {

enum class Method { lut, fit };
Method parse_method(std::string_view name);  // "lut" or "fit"; throws std::invalid_argument
std::string_view to_string(Method method);

enum class RefusalReason {
  touches_window_edge,  // part of the silhouette may lie outside the window
  parts_touching,       // larger than any library part: parts touching or overlapping
  too_noisy,            // too many isolated specks to trust any silhouette
  incomplete,           // still reaching the last row when the frames ran out
  no_part,              // nothing but specks in the image
};
std::string_view to_string(RefusalReason reason);

struct AnalysisConfig {
  Method method = Method::fit;
  double lut_resolution_deg = 5.0;    // set-up phase step (1–10° in the thesis)
  int lut_parameters = 4;             // P1 … Pn matched in the operational phase (1–6)
  double min_blob_area_mm2 = 25.0;    // smaller blobs are specks of noise
  double max_noise_fraction = 0.01;   // share of background pixels in specks beyond which the image is refused
  double area_tolerance = 0.12;       // relative area difference allowed between a silhouette and a part
  double unknown_score = 3.0;         // fit score beyond which a silhouette is not that part
  double min_inlier_fraction = 0.85;  // edge samples that must fit
  FitOptions fit;
  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// The pixel grid being analysed.
struct ImageGeometry {
  int width = 128;
  int frame_rows = 64;
  Vec2 mm_per_px = Vec2(265.0 / 128, 46.0 / 64);
};

struct SecondMoments {
  double xx = 0, xy = 0, yy = 0;  // central, ∫(x − x̄)² dA etc. over the pixel areas (mm⁴)
};

struct Rectangle {
  Vec2 centre_mm = Vec2::Zero();
  Vec2 size_mm = Vec2::Zero();  // along angle_rad, and across it
  double angle_rad = 0;
};

struct Sighting {
  std::string identity;   // a library part's name, or "unknown"
  int part_index = -1;    // into the library; −1 when unknown
  double confidence = 0;  // 0 … 1
  Vec2 centroid_mm = Vec2::Zero();
  double area_mm2 = 0;            // of the silhouette on the image plane
  double theta_rad = 0;           // of the part's x axis, in [0, symmetry); principal axis when unknown
  double symmetry_rad = 0;        // the period θ is reported modulo (π for an unknown shape)
  double principal_axis_rad = 0;  // of the second moments, in [0, π)
  SecondMoments moments;
  Rectangle bounding;                                          // in the image axes
  Rectangle circumscribing;                                    // of least area (of the pixel squares' hull)
  RectangleParameters parameters{};                            // P1 … P6 (orientation.hpp)
  double fit_score = std::numeric_limits<double>::infinity();  // of the named part (best candidate when unknown)
  Blob blob;                                                   // raw sums, extremes and pixels per frame
};

struct Refused {
  RefusalReason reason;
  std::string detail;
  Vec2 centroid_mm = Vec2::Zero();
  double area_mm2 = 0;
};

struct Analysis {
  std::vector<Sighting> parts;
  std::vector<Refused> refusals;
  double noise_fraction = 0;  // share of background pixels in specks
  int rows = 0;
};

class Analyzer {
 public:
  // Set-up phase: contour models for every part, and the look-up tables when the method is lut.
  // camera_height_mm (finite) magnifies each part's top face by H / (H − thickness); infinite: none.
  Analyzer(PartsLibrary library, ImageGeometry geometry, AnalysisConfig config,
           double camera_height_mm = std::numeric_limits<double>::infinity());

  const PartsLibrary& library() const { return *library_; }
  const ImageGeometry& geometry() const { return geometry_; }
  const AnalysisConfig& config() const { return config_; }
  double magnification(std::size_t part) const { return magnification_[part]; }

  // Incremental use: begin, add each frame as it arrives, finish after the last.
  void begin();
  void add(const BinaryImage& frame);
  // Pixels of the largest blob still reaching the last row added (it continues in the next frame).
  std::int64_t largest_open_blob() const { return labeller_.largest_open_blob(); }
  int rows() const { return labeller_.rows(); }
  // Blobs reaching the last row are refused as incomplete when frames_ran_out, else as touching the
  // window edge.
  Analysis finish(bool frames_ran_out);

  // A whole image at once.
  Analysis analyze(const BinaryImage& image);

 private:
  void describe(const Blob& blob, Sighting& s) const;
  void identify(const Blob& blob, Sighting& s);

  std::shared_ptr<const PartsLibrary> library_;
  ImageGeometry geometry_;
  AnalysisConfig config_;
  std::vector<double> magnification_;
  std::vector<ContourModel> models_;
  std::vector<ParameterTable> tables_;
  Labeller labeller_;
  Components components_;
  std::vector<FitSample> samples_;
};

}  // namespace workcell::vision
