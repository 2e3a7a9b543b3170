#include "workcell/design/cell.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include "workcell/config/reader.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/vision/parts.hpp"
#include "workcell/vision/settings.hpp"

namespace workcell::design {

using config::Range;
using units::deg;
using units::mm;
using units::ms;

const char* to_string(Scheme scheme) {
  switch (scheme) {
    case Scheme::home: return "1 (wait at home)";
    case Scheme::waiting_position: return "2 (move to a waiting position at the detection)";
    case Scheme::upstream_limit: return "3 (wait at the upstream limit)";
  }
  return "?";
}

double analysis_time(const VisionTiming& v, double belt_speed) {
  double done = 0.0;
  for (int i = 0; i < v.frames; ++i) {
    const double captured = i * v.frame_length / belt_speed;
    done = std::max(done, captured + v.transfer_time) + v.analysis_time_per_frame;
  }
  return done + v.matching_time;
}

Vec3 Cell::waiting_position() const {
  Vec3 w = home;
  if (waiting_x)
    w.x() = *waiting_x;
  else if (waiting_fraction)
    w.x() = camera_x + *waiting_fraction * distance();
  else
    w.x() = scheme == Scheme::upstream_limit ? upstream_limit : camera_x + distance() / 3.0;
  return w;
}

Vec3 Cell::rest_position() const { return scheme == Scheme::upstream_limit ? waiting_position() : home; }

Cell with_distance(Cell cell, double distance) {
  cell.camera_x = cell.home.x() - distance;
  return cell;
}

namespace {

// N_f: the frames the camera takes of a part this long, one every frame_length of belt travel.
int frames_over(double length, double frame_length) {
  return std::max(1, static_cast<int>(std::ceil(length / frame_length - 1e-9)));
}

// What the camera station tells about the part: where the detector is, and the parts library
// when the camera locates the part (its outline then sets the frames).
struct Station {
  double detector_offset;
  std::optional<vision::PartsLibrary> parts;
};

// The camera station and the vision task's timing.
Station read_station(config::Table& root, Cell& c) {
  auto cam = root.table("camera");
  c.camera_x = cam.number("station_x_mm", Range::between(-10000, 10000), "mm") * mm;
  if (c.camera_x >= c.upstream_limit)
    cam.fail("station_x_mm", fmt::format("the camera station must be upstream of the working envelope (x < {:.1f} mm)",
                                         c.upstream_limit / mm));
  c.vision.frame_length = cam.number_or("frame_length_mm", 46, Range::between(1, 1000), "mm") * mm;
  c.vision.transfer_time = cam.number_or("transfer_overhead_ms", 14, Range::between(0, 1000), "ms") * ms;
  double detector_offset_mm = 18;
  if (auto det = root.optional_table("detector"))
    detector_offset_mm = det->number_or("offset_mm", detector_offset_mm, Range::between(-1000, 1000), "mm");
  Station station{detector_offset_mm * mm, std::nullopt};
  double processing_ms = 29.3, matching_ms = 15;
  bool camera = false;
  std::string parts_file;
  if (auto task = root.optional_table("vision")) {
    processing_ms = task->number_or("processing_ms_per_frame", processing_ms, Range::between(0, 10000), "ms");
    matching_ms = task->number_or("matching_ms", matching_ms, Range::between(0, 10000), "ms");
    camera = task->choice_or("source", "ground-truth", {"ground-truth", "camera"}) == "camera";
    parts_file = task->string_or("parts_file", "");  // "": the data directory's, looked for only when needed
  }
  c.vision.analysis_time_per_frame = processing_ms * ms;
  c.vision.matching_time = matching_ms * ms;
  if (!camera) return station;
  try {
    const auto file = vision::PartsLibrary::named_file(c.source, parts_file);
    c.inputs.push_back(file);
    station.parts = vision::PartsLibrary::load(file);
  } catch (const std::invalid_argument& e) {
    root.optional_table("vision")->fail("parts_file", e.what());
  } catch (const config::Error& e) {
    for (const auto& issue : e.issues()) root.fail("vision", issue.to_string());
  }
  return station;
}

// The part (its frames and where its target point is at the detection) and the effector's target
// on it, across and above the belt as the simulator places it.
void read_workpiece(config::Table w, Cell& c, const Station& station, double centreline_y, double surface_z) {
  c.target_y = centreline_y + w.number("lateral_mm", Range::between(-1000, 1000), "mm") * mm;
  c.target_z = surface_z + w.number("height_mm", Range::between(-1000, 1000), "mm") * mm;
  const std::string part = w.string_or("part", "");
  const double theta = w.number_or("theta_deg", 0, Range::between(-360, 360), "deg") * deg;
  const auto length = w.optional_number("length_mm", Range::between(1, 1000), "mm");
  const bool has_frames = w.has("frames");
  const int frames = static_cast<int>(w.integer_or("frames", 1, 1, 100));
  if (length && has_frames) w.fail("frames", "give length_mm or frames, not both");
  if (station.parts) {
    // The camera sees the library part: its outline, not length_mm or frames, sets the frames.
    if (length || has_frames)
      w.fail(length ? "length_mm" : "frames", "the library part's outline sets its size with the camera");
    if (part.empty()) {
      w.fail("part", "the camera needs the part's name in the parts library");
      return;
    }
    try {
      const auto extent = station.parts->get(part).extent_along(theta);
      c.vision.frames = frames_over(extent.length_mm * mm, c.vision.frame_length);
      c.part_offset = station.detector_offset - extent.leading_mm * mm;
    } catch (const std::invalid_argument& e) {
      w.fail("part", e.what());
    }
  } else if (has_frames) {
    // A part known only by its frame count is the paper's point at the station line.
    c.vision.frames = frames;
    c.part_offset = station.detector_offset;
  } else {
    // The detector fires on the leading edge; the target is the centroid.
    const double extent = length.value_or(100) * mm;
    c.vision.frames = frames_over(extent, c.vision.frame_length);
    c.part_offset = station.detector_offset - 0.5 * extent;
  }
}

void read_robot(config::Table r, Cell& c) {
  const auto home = r.numbers("home_mm", 3, Range::between(-5000, 5000), "mm");
  c.home = Vec3(home[0], home[1], home[2]) * mm;
  if (std::isfinite(c.home.x()) && (c.home.x() < c.upstream_limit || c.home.x() > c.downstream_limit))
    r.fail("home_mm", fmt::format("home x = {:.1f} mm must lie inside the working envelope [{:.1f}, {:.1f}] mm",
                                  c.home.x() / mm, c.upstream_limit / mm, c.downstream_limit / mm));
  c.return_speed = r.number_or("return_speed_mm_s", 200, Range::between(0, 5000).with_lo_open(), "mm/s") * mm;
  c.return_acceleration =
      r.number_or("return_acceleration_mm_s2", 1000, Range::between(0, 1e5).with_lo_open(), "mm/s²") * mm;
}

// τs is the controller's clock; τd is the robot's own controller's (motion_controller), by default
// the delay the path model assumes (controller.preparatory_delay_ms), as in the simulator.
// detection_phase_ms is the design's own: where the samples fall relative to the detection.
void read_controller(config::Table& root, Cell& c) {
  double sample_period_ms = 28.8, preparatory_delay_ms = 67.3, detection_phase_ms = 0;
  if (auto t = root.optional_table("controller")) {
    sample_period_ms = t->number_or("sample_period_ms", sample_period_ms, Range::between(0.1, 1000), "ms");
    preparatory_delay_ms = t->number_or("preparatory_delay_ms", preparatory_delay_ms, Range::between(0, 10000), "ms");
    detection_phase_ms = t->number_or("detection_phase_ms", detection_phase_ms, Range::between(0, 1000), "ms");
    if (detection_phase_ms > sample_period_ms) t->fail("detection_phase_ms", "must not exceed sample_period_ms");
  }
  if (auto t = root.optional_table("motion_controller"))
    preparatory_delay_ms = t->number_or("preparatory_delay_ms", preparatory_delay_ms, Range::between(0, 10000), "ms");
  c.controller = {sample_period_ms * ms, preparatory_delay_ms * ms, detection_phase_ms * ms};
}

void read_supervisor(config::Table& root, Cell& c) {
  auto t = root.optional_table("supervisor");
  if (!t) return;
  c.scheme = static_cast<Scheme>(t->integer_or("scheme", 1, 1, 3));
  c.waiting_x = t->optional_number("waiting_x_mm", Range::between(-10000, 10000), "mm");
  if (c.waiting_x) *c.waiting_x *= mm;
  c.waiting_fraction = t->optional_number("waiting_fraction", Range::between(0, 1), "(d/D)");
  if (c.waiting_x && c.waiting_fraction) t->fail("waiting_fraction", "give waiting_x_mm or waiting_fraction, not both");
  const double w = c.waiting_position().x();
  if (c.scheme != Scheme::home && (w < c.upstream_limit - 1e-9 || w > c.downstream_limit))
    t->fail(c.waiting_x ? "waiting_x_mm" : "waiting_fraction",
            fmt::format("the waiting position x = {:.1f} mm lies outside the working envelope [{:.1f}, {:.1f}] mm",
                        w / mm, c.upstream_limit / mm, c.downstream_limit / mm));
}

// What a scenario says about the run rather than the cell (docs/scenario.md): the belt's
// disturbances, the encoder, the camera model, sensor noise, the arm's models, the path model, the
// outer loop, the part's drift and the wrist camera, the output. Accepted unused, so that every scenario is a cell
// file; the camera station's settings are checked as the simulator checks them.
void accept_run_settings(config::Table& root) {
  const auto accept = [&root](std::string_view table, std::initializer_list<std::string_view> keys) {
    if (auto t = root.optional_table(table)) t->ignore(keys);
  };
  accept("conveyor", {"profile", "stop_time_s", "restart_time_s", "ripple_amplitude_mm_s", "ripple_period_s",
                      "regulation_error_pct", "regulation_time_constant_s", "max_acceleration_mm_s2", "seed"});
  if (auto belt = root.optional_table("conveyor"))
    for (auto& step : belt->tables("steps")) step.ignore({"time_s", "speed_mm_s"});
  accept("belt_encoder", {"resolution_mm", "scale_error_pct"});
  accept("vision", {"position_noise_mm", "orientation_noise_deg", "seed"});
  if (auto task = root.optional_table("vision")) vision::read_station_config(*task);
  accept("workpiece", {"width_mm", "start_x_mm"});
  accept("robot", {"arm", "model", "tool_mm", "controller_model", "controller_tool_mm", "posture", "payload_kg"});
  accept("controller", {"total_delay_ms", "speed_window_samples", "belt_estimator", "belt_speed_noise_mm_s",
                        "belt_count_noise_mm", "belt_regulation_percent", "belt_regulation_time_constant_s"});
  accept("motion_controller", {"alter_quantum_mm", "max_speed_mm_s", "alter_rotation_quantum_deg",
                               "max_rotation_speed_deg_s", "scale_error_pct", "fine_step_ms"});
  accept("path", {"model", "delays", "lead_mm", "solver", "segments", "acceleration_mm_s2", "jerk_mm_s3",
                  "departure_acceleration_mm_s2", "departure_jerk_mm_s3", "approach_acceleration_mm_s2",
                  "orient_effector", "rotation_speed_deg_s"});
  accept("feedback", {"enabled", "kc", "ti_s", "td_s", "max_output_mm", "max_step_mm", "sample_period_ms", "delay_ms",
                      "manoeuvre_hold_ms", "manoeuvre_speed_step_mm_s", "model", "tool_mm", "predictor"});
  accept("drift", {"step_time_s", "step_mm", "step_deg", "rate_start_s", "rate_end_s", "rate_mm_s", "rate_deg_s",
                   "vibration_mm", "vibration_deg", "vibration_time_constant_s", "seed"});
  accept("wrist_camera", {"columns", "rows", "field_mm", "offset_mm", "mount_angle_deg", "recharge_s",
                          "noise_probability", "measure_after_s", "settle_time_s", "offset_speed_mm_s", "correct"});
  accept("simulation", {"max_time_s", "interception_tolerance_mm", "sync_tolerance_mm"});
  accept("output", {"directory", "html_report", "settling_time_s"});
}

// The keys, units, ranges and defaults are the scenario's (src/sim/scenario.cpp): a key a cell file
// leaves out means what it means to the simulator (tests/design/cell_test.cpp checks both readers agree).
Cell read(config::Document& doc) {
  Cell c;
  c.source = doc.source_name();
  auto root = doc.root();
  c.name = doc.name();
  c.description = root.string_or("description", "");
  auto belt = root.table("conveyor");
  c.belt_speed = belt.number("speed_mm_s", Range::between(0, 2000).with_lo_open(), "mm/s") * mm;
  const double centreline_y = belt.number_or("centreline_y_mm", 0, Range::between(-5000, 5000), "mm") * mm;
  const double surface_z = belt.number_or("surface_z_mm", 0, Range::between(-5000, 5000), "mm") * mm;

  auto env = root.table("envelope");
  c.upstream_limit = env.number("upstream_limit_mm", Range::between(-10000, 10000), "mm") * mm;
  c.downstream_limit = env.number("downstream_limit_mm", Range::between(-10000, 10000), "mm") * mm;
  if (c.downstream_limit <= c.upstream_limit)
    env.fail("downstream_limit_mm", "must be downstream of (greater than) upstream_limit_mm");

  const auto station = read_station(root, c);
  read_workpiece(root.table("workpiece"), c, station, centreline_y, surface_z);
  read_robot(root.table("robot"), c);
  c.robot_speed = root.table("path").number("robot_speed_mm_s", Range::between(0, 5000).with_lo_open(), "mm/s") * mm;
  read_controller(root, c);
  read_supervisor(root, c);
  accept_run_settings(root);

  if (auto ap = root.optional_table("approach")) {
    c.approach_height = ap->number_or("height_mm", 0, Range::between(0, 2000), "mm") * mm;
    if (c.approach_height > 0.0)
      c.approach_speed = ap->number("speed_mm_s", Range::between(0, 5000).with_lo_open(), "mm/s") * mm;
  }
  if (auto d = root.optional_table("design")) {
    c.optimal_tolerance = d->number_or("optimal_tolerance_mm", 10, Range::between(0, 10000).with_lo_open(), "mm") * mm;
    if (!d->boolean_or("controller_delays", true)) c.controller = {};  // the paper's model
  }
  doc.finish();
  return c;
}

}  // namespace

Cell load_cell(const std::filesystem::path& file) {
  auto doc = config::Document::from_file(file);
  return read(doc);
}

Cell parse_cell(std::string_view text, const std::string& source_name) {
  auto doc = config::Document::from_string(text, source_name);
  return read(doc);
}

Cell cell_from_scenario(const sim::Scenario& s) {
  const auto& plant = s.plant;
  const auto& cycle = s.controller.cycle;
  Cell c;
  c.name = s.name;
  c.description = s.description;
  c.source = s.source;
  c.belt_speed = plant.conveyor.nominal_speed;
  c.camera_x = plant.camera.station_x;
  c.part_offset = plant.camera.detector_offset - plant.workpiece.leading_extent;
  c.vision.frame_length = plant.camera.frame_length;
  c.vision.frames = frames_over(plant.workpiece.length, plant.camera.frame_length);
  c.vision.transfer_time = plant.camera.transfer_overhead;
  c.vision.analysis_time_per_frame = plant.vision.processing_per_frame;
  c.vision.matching_time = plant.vision.matching_time;
  c.home = cycle.home;
  c.target_y = plant.conveyor.centreline_y + plant.workpiece.lateral;
  c.target_z = plant.conveyor.surface_z + plant.workpiece.height;
  c.robot_speed = s.controller.path.settings.robot_speed;
  c.return_speed = cycle.return_move.speed;
  c.return_acceleration = cycle.return_move.acceleration;
  c.upstream_limit = cycle.envelope.upstream_limit;
  c.downstream_limit = cycle.envelope.downstream_limit;
  c.scheme = static_cast<Scheme>(static_cast<int>(cycle.scheme));
  if (c.scheme != Scheme::home) c.waiting_x = cycle.waiting_position.x();
  // The scenario fixes no clock phase: the caller sets detection_phase from a run's detect time.
  c.controller = {s.controller.timing.sample_period, plant.motion_controller.preparatory_delay, 0.0};
  return c;
}

}  // namespace workcell::design
