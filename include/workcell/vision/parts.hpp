#pragma once
// The parts library: flat parts described as outlines of straight edges and circular arcs, combined
// in order (material added or cut away), each with its thickness and rotational symmetry.
//
// Part frame: right-handed, x and y in the plane of the part seen from above (y is 90° counter-
// clockwise from x), z up. After loading, every part is re-centred so that the origin of its frame
// is its area centroid; the axes keep the directions of the file's drawing. A part's pose is the
// position of that origin and the rotation of those axes.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace workcell::vision {

using Vec2 = Eigen::Vector2d;

// A straight piece of outline from a to b; for the true outline of a part, material is on the left.
struct Segment {
  Vec2 a;
  Vec2 b;
};

// An outline as drawn: vertices in order with, for the edge leaving each vertex, its bulge
// (DXF convention: tan of a quarter of the arc's included angle; 0 = straight, +1 = a half circle
// turning counter-clockwise, negative = clockwise).
struct Outline {
  std::vector<Vec2> vertices;
  std::vector<double> bulges;  // empty (all straight) or one per vertex
  bool cut = false;            // removes material (a hole, a keyway) from what came before

  static Outline circle(Vec2 centre, double radius_mm, bool cut = false);
};

// One outline flattened to a closed polygon (arcs become chords within kChordError_mm).
struct Region {
  std::vector<Vec2> vertices;
  bool cut = false;
};

inline constexpr double kChordError_mm = 0.02;

class Part {
 public:
  // Flattens the outlines, finds the true boundary and re-centres the part on its centroid.
  // Throws std::invalid_argument when the outlines leave no material or are degenerate.
  Part(std::string name, double symmetry_deg, double thickness_mm, const std::vector<Outline>& outlines);

  const std::string& name() const { return name_; }
  double symmetry_rad() const { return symmetry_rad_; }  // 2π when the part has no rotational symmetry
  double thickness_mm() const { return thickness_mm_; }
  double area_mm2() const { return area_mm2_; }
  // Where the drawing's origin lies in the (centroid-origin) part frame.
  const Vec2& drawing_origin() const { return drawing_origin_; }
  const std::vector<Region>& regions() const { return regions_; }
  // The true outline: the pieces of region edges where the material starts or stops.
  const std::vector<Segment>& boundary() const { return boundary_; }
  // Largest distance from the centroid to the outline.
  double radius_mm() const { return radius_mm_; }
  // Whether p (part frame, mm) lies in the material.
  bool contains(const Vec2& p) const;
  // The part's extent along the belt when it lies at orientation θ (rad): its whole length, and
  // how much of it lies ahead (downstream) of the centroid, mm.
  struct Extent {
    double length_mm = 0.0;
    double leading_mm = 0.0;
  };
  Extent extent_along(double theta) const;

 private:
  std::string name_;
  double symmetry_rad_;
  double thickness_mm_;
  std::vector<Region> regions_;
  std::vector<Segment> boundary_;
  double area_mm2_ = 0;
  double radius_mm_ = 0;
  Vec2 drawing_origin_ = Vec2::Zero();
};

// Whether a point lies inside the ordered add/cut combination of regions (even-odd per region).
bool regions_contain(const std::vector<Region>& regions, const Vec2& p);

class PartsLibrary {
 public:
  explicit PartsLibrary(std::vector<Part> parts);
  // Reads a TOML library ([[part]] tables with [[part.outline]]s); throws config::Error naming the
  // file, line and key of every problem.
  static PartsLibrary load(const std::filesystem::path& file);
  static PartsLibrary from_string(std::string_view toml, const std::string& source_name);
  // data/parts.toml in the data directory (config::data_directory()).
  static std::filesystem::path default_file();
  // The library file a file names with its `parts_file` key: "" is default_file(); a path is taken
  // from the naming file's folder (config::resolve_named_file, which throws std::invalid_argument
  // for one outside the data directory and that folder).
  static std::filesystem::path named_file(const std::filesystem::path& naming_file, std::string_view value);

  const std::vector<Part>& parts() const { return parts_; }
  // Index of the named part; throws std::invalid_argument listing the known names when absent.
  std::size_t index_of(std::string_view name) const;
  const Part& get(std::string_view name) const { return parts_[index_of(name)]; }
  double largest_area_mm2() const;

 private:
  std::vector<Part> parts_;
};

}  // namespace workcell::vision
