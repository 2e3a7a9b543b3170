#include "workcell/vision/parts.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "workcell/config/data_directory.hpp"
#include "workcell/config/reader.hpp"

namespace workcell::vision {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Appends the points after `from` up to and including `to` along an edge with the given bulge.
void flatten_edge(const Vec2& from, const Vec2& to, double bulge, std::vector<Vec2>& out) {
  const Vec2 chord = to - from;
  const double c = chord.norm();
  if (std::abs(bulge) < 1e-12 || c == 0.0) {
    out.push_back(to);
    return;
  }
  const double sweep = 4.0 * std::atan(bulge);  // counter-clockwise positive
  const double radius = c / (2.0 * std::sin(std::abs(sweep) / 2.0));
  // A counter-clockwise arc bulges to the right of its chord.
  const Vec2 right(chord.y() / c, -chord.x() / c);
  const double sagitta = bulge * c / 2.0;
  const Vec2 centre = (from + to) / 2.0 + right * (sagitta - std::copysign(radius, sagitta));
  const double step_max = 2.0 * std::acos(std::max(-1.0, 1.0 - kChordError_mm / radius));
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(sweep) / step_max)));
  const double a0 = std::atan2(from.y() - centre.y(), from.x() - centre.x());
  for (int k = 1; k < n; ++k) {
    const double a = a0 + sweep * k / n;
    out.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a));
  }
  out.push_back(to);
}

Region flatten(const Outline& outline) {
  const auto& v = outline.vertices;
  if (v.size() < 2) throw std::invalid_argument("an outline needs at least two vertices");
  if (!outline.bulges.empty() && outline.bulges.size() != v.size())
    throw std::invalid_argument(fmt::format("an outline with {} vertices needs {} bulges (one per edge), got {}",
                                            v.size(), v.size(), outline.bulges.size()));
  Region r;
  r.cut = outline.cut;
  r.vertices.push_back(v.front());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double bulge = outline.bulges.empty() ? 0.0 : outline.bulges[i];
    flatten_edge(v[i], v[(i + 1) % v.size()], bulge, r.vertices);
  }
  r.vertices.pop_back();  // the closing point repeats the first
  if (r.vertices.size() < 3) throw std::invalid_argument("an outline must enclose an area");
  return r;
}

bool polygon_contains(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

// Parameters along p0→p1 where it properly crosses q0→q1.
void add_crossing(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1, std::vector<double>& ts) {
  const Vec2 r = p1 - p0;
  const Vec2 s = q1 - q0;
  const double den = cross(r, s);
  if (std::abs(den) < 1e-15) return;  // parallel: coincident pieces are resolved by the side test
  const double t = cross(q0 - p0, s) / den;
  const double u = cross(q0 - p0, r) / den;
  if (t > 1e-12 && t < 1 - 1e-12 && u >= 0 && u <= 1) ts.push_back(t);
}

bool same_segment(const Segment& x, const Segment& y) {
  constexpr double tol = 1e-9;
  return (x.a - y.a).norm() < tol && (x.b - y.b).norm() < tol;
}

std::vector<Segment> true_boundary(const std::vector<Region>& regions) {
  std::vector<Segment> out;
  for (std::size_t ri = 0; ri < regions.size(); ++ri) {
    const auto& poly = regions[ri].vertices;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2 p0 = poly[i];
      const Vec2 p1 = poly[(i + 1) % poly.size()];
      std::vector<double> ts{0.0, 1.0};
      for (std::size_t rj = 0; rj < regions.size(); ++rj) {
        if (rj == ri) continue;
        const auto& other = regions[rj].vertices;
        for (std::size_t j = 0; j < other.size(); ++j)
          add_crossing(p0, p1, other[j], other[(j + 1) % other.size()], ts);
      }
      std::sort(ts.begin(), ts.end());
      for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
        const Vec2 a = p0 + (p1 - p0) * ts[k];
        const Vec2 b = p0 + (p1 - p0) * ts[k + 1];
        const double len = (b - a).norm();
        if (len < 1e-12) continue;
        const Vec2 mid = (a + b) / 2.0;
        const Vec2 left = Vec2(a.y() - b.y(), b.x() - a.x()) / len * 1e-7;
        const bool in_left = regions_contain(regions, mid + left);
        const bool in_right = regions_contain(regions, mid - left);
        if (in_left == in_right) continue;
        const Segment seg = in_left ? Segment{a, b} : Segment{b, a};
        if (std::none_of(out.begin(), out.end(), [&](const Segment& s) { return same_segment(s, seg); }))
          out.push_back(seg);
      }
    }
  }
  return out;
}

}  // namespace

Outline Outline::circle(Vec2 centre, double radius_mm, bool cut) {
  return Outline{{centre + Vec2(radius_mm, 0), centre - Vec2(radius_mm, 0)}, {1.0, 1.0}, cut};
}

bool regions_contain(const std::vector<Region>& regions, const Vec2& p) {
  bool inside = false;
  for (const auto& r : regions) {
    const bool in = polygon_contains(r.vertices, p);
    inside = r.cut ? inside && !in : inside || in;
  }
  return inside;
}

Part::Part(std::string name, double symmetry_deg, double thickness_mm, const std::vector<Outline>& outlines)
    : name_(std::move(name)), symmetry_rad_(symmetry_deg * std::numbers::pi / 180.0), thickness_mm_(thickness_mm) {
  const double folds = 360.0 / symmetry_deg;
  if (!(symmetry_deg > 0 && symmetry_deg <= 360) || std::abs(folds - std::round(folds)) > 1e-9)
    throw std::invalid_argument(fmt::format("symmetry {}° does not divide 360°", symmetry_deg));
  if (!(thickness_mm >= 0)) throw std::invalid_argument("thickness must not be negative");
  if (outlines.empty()) throw std::invalid_argument("a part needs at least one outline");
  if (outlines.size() > 32) throw std::invalid_argument("a part may have at most 32 outlines");
  for (const auto& o : outlines) regions_.push_back(flatten(o));
  boundary_ = true_boundary(regions_);
  // Green's theorem over the true outline (material on the left).
  double a2 = 0;
  Vec2 c = Vec2::Zero();
  for (const auto& s : boundary_) {
    const double w = cross(s.a, s.b);
    a2 += w;
    c += (s.a + s.b) * w;
  }
  if (!(a2 > 1e-9)) throw std::invalid_argument("the outlines leave no material");
  area_mm2_ = a2 / 2.0;
  c /= 3.0 * a2;
  drawing_origin_ = -c;
  for (auto& r : regions_)
    for (auto& v : r.vertices) v -= c;
  for (auto& s : boundary_) {
    s.a -= c;
    s.b -= c;
    radius_mm_ = std::max({radius_mm_, s.a.norm(), s.b.norm()});
  }
}

bool Part::contains(const Vec2& p) const { return regions_contain(regions_, p); }

Part::Extent Part::extent_along(double theta) const {
  double lo = 0, hi = 0;
  for (const auto& seg : boundary_) {
    const double x = std::cos(theta) * seg.a.x() - std::sin(theta) * seg.a.y();
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return {hi - lo, hi};
}

PartsLibrary::PartsLibrary(std::vector<Part> parts) : parts_(std::move(parts)) {
  if (parts_.empty()) throw std::invalid_argument("a parts library needs at least one part");
}

namespace {

PartsLibrary read_library(config::Document& doc) {
  auto root = doc.root();
  std::vector<Part> parts;
  auto tables = root.tables("part");
  if (tables.empty()) root.fail("part", "a parts library needs at least one [[part]]");
  for (auto& t : tables) {
    const std::string name = t.string("name");
    const double symmetry = t.number("symmetry_deg", config::Range{0, 360, true, false}, "deg");
    const bool symmetry_ok =
        std::isfinite(symmetry) && std::abs(360.0 / symmetry - std::round(360.0 / symmetry)) < 1e-9;
    if (std::isfinite(symmetry) && !symmetry_ok)
      t.fail("symmetry_deg", fmt::format("{}° does not divide 360° (use 360 for a part without symmetry)", symmetry));
    const double thickness = t.number("thickness_mm", config::Range::at_least(0), "mm");
    std::vector<Outline> outlines;
    auto outline_tables = t.tables("outline");
    if (outline_tables.empty()) t.fail("outline", "a part needs at least one [[part.outline]]");
    bool outlines_ok = true;
    for (auto& o : outline_tables) {
      Outline outline;
      outline.cut = o.boolean_or("cut", false);
      const auto points = o.optional_numbers("points_mm", 0, config::Range::any(), "mm");
      const auto circle = o.optional_numbers("circle_mm", 3, config::Range::any(), "mm");
      if (points.has_value() == circle.has_value()) {
        o.fail(points ? "circle_mm" : "points_mm", "an outline has either points_mm or circle_mm");
        outlines_ok = false;
        continue;
      }
      if (circle) {
        if (!((*circle)[2] > 0)) {
          o.fail("circle_mm", "the radius (third number) must be positive");
          outlines_ok = false;
          continue;
        }
        outline = Outline::circle({(*circle)[0], (*circle)[1]}, (*circle)[2], outline.cut);
      } else {
        if (points->size() % 2 != 0 || points->size() < 6) {
          o.fail("points_mm",
                 fmt::format("expected x, y pairs of at least 3 vertices, got {} numbers", points->size()));
          outlines_ok = false;
          continue;
        }
        for (std::size_t i = 0; i < points->size(); i += 2)
          outline.vertices.emplace_back((*points)[i], (*points)[i + 1]);
        if (auto bulges = o.optional_numbers("bulges", outline.vertices.size(), config::Range::any()))
          outline.bulges = *bulges;
        else if (o.has("bulges"))
          outlines_ok = false;
      }
      outlines.push_back(std::move(outline));
    }
    if (name.empty() || !outlines_ok || outline_tables.empty() || !symmetry_ok || !std::isfinite(thickness)) continue;
    if (std::any_of(parts.begin(), parts.end(), [&](const Part& p) { return p.name() == name; })) {
      t.fail("name", fmt::format("part '{}' is defined twice", name));
      continue;
    }
    try {
      parts.emplace_back(name, symmetry, thickness, outlines);
    } catch (const std::invalid_argument& e) {
      t.fail("outline", fmt::format("part '{}': {}", name, e.what()));
    }
  }
  doc.finish();
  return PartsLibrary(std::move(parts));
}

}  // namespace

PartsLibrary PartsLibrary::load(const std::filesystem::path& file) {
  auto doc = config::Document::from_file(file);
  return read_library(doc);
}

PartsLibrary PartsLibrary::from_string(std::string_view toml, const std::string& source_name) {
  auto doc = config::Document::from_string(toml, source_name);
  return read_library(doc);
}

std::filesystem::path PartsLibrary::default_file() { return config::data_directory().path / "data" / "parts.toml"; }

std::filesystem::path PartsLibrary::named_file(const std::filesystem::path& naming_file, std::string_view value) {
  return value.empty() ? default_file() : config::resolve_named_file(naming_file, value);
}

std::size_t PartsLibrary::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < parts_.size(); ++i)
    if (parts_[i].name() == name) return i;
  std::string known;
  for (const auto& p : parts_) known += (known.empty() ? "" : ", ") + p.name();
  throw std::invalid_argument(fmt::format("no part '{}' in the parts library (known: {})", name, known));
}

double PartsLibrary::largest_area_mm2() const {
  double a = 0;
  for (const auto& p : parts_) a = std::max(a, p.area_mm2());
  return a;
}

}  // namespace workcell::vision
