#include "workcell/line/line_simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "workcell/sim/simulation.hpp"

namespace workcell::line {

namespace {

// How long after a cycle's t = 0 its part is detected, at least: the controller's tasks have run a
// few samples (the belt speed's window) before.
constexpr double kDetectionLead = 0.5;  // s

// What the line keeps of one robot's cycle for one part.
struct Cycle {
  Candidate candidate;
  std::optional<double> detection, observation, interception, sync_start, sync_end, back_at_rest;
  std::optional<double> sync_error_rms, sync_error_max;
  std::optional<std::array<double, 6>> peak_torques;  // N·m
};

std::optional<double> shifted(const std::optional<double>& t, double offset) {
  return t ? std::optional<double>(*t + offset) : std::nullopt;
}

Cycle run_cycle(const LineScenario& line, const LineRobot& robot, const StreamPart& part) {
  const auto placed = place_cycle(line, robot, part);
  const auto s = sim::simulate(placed.scenario).summary;
  const double offset = placed.time_offset;
  Cycle c;
  c.detection = shifted(s.detect_time, offset);
  c.observation = shifted(s.observation_time, offset);
  c.interception = shifted(s.interception_time, offset);
  c.sync_start = shifted(s.sync_start_time, offset);
  c.sync_end = shifted(s.sync_end_time, offset);
  if (s.detect_time && s.cycle_time) c.back_at_rest = *s.detect_time + *s.cycle_time + offset;
  if (s.sync_error) c.sync_error_rms = s.sync_error->rms, c.sync_error_max = s.sync_error->max;
  if (s.torques) c.peak_torques = s.torques->peak;
  auto& k = c.candidate;
  if (s.status != "ok" && s.status != "degraded") {
    k.refusal = s.status + (s.reason.empty() ? "" : ": " + s.reason);
  } else if (!c.sync_start || !c.sync_end || !c.back_at_rest || !s.departure_time) {
    k.refusal = "its cycle did not synchronise and return";
  } else if (*c.sync_end - *c.sync_start < robot.work_time) {
    k.refusal = fmt::format("synchronised {:.3f} s, less than its work time {:.3f} s", *c.sync_end - *c.sync_start,
                            robot.work_time);
  } else {
    k.reachable = true;
    // Scheme 2 leaves for the waiting position at the detection; the others hold at rest until
    // their first interception increment (after any wait for the part to reach the envelope).
    const bool leaves_at_detection = robot.cell.controller.cycle.scheme == control::ControlScheme::wait_after_detection;
    k.need_time = (leaves_at_detection ? *c.detection : *s.departure_time + offset);
    k.done_time = *c.back_at_rest;
  }
  return c;
}

bool known_type(const LineScenario& line, const std::string& type) {
  if (type.empty()) return true;  // the cell's own workpiece, a plain box with ground-truth vision
  try {
    line.parts->index_of(type);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

// The object queue replayed in time order from the decisions: entries in at their observation
// (rejected ones at once), out when served, or as missed once the encoder puts them past the last
// window. Fills each record's outcome, reason and time from its departure.
int replay_queue(const LineScenario& line, std::vector<PartRecord>& records) {
  const double v = line.belt_speed();
  const EncoderCounter counter(line.encoder_bits, line.robots.front().cell.plant.encoder_resolution);
  const auto reading = [&](double t) {
    return counter.reading(line.encoder_start_count + std::llround(v * t / counter.resolution()));
  };
  const double last_end = line.robots.back().window_end();
  struct Event {
    double time;
    int order;  // entries enter before others leave at the same instant
    std::size_t part;
  };
  std::vector<Event> events;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const double in = r.observation.value_or(r.part.arrival);
    events.push_back({in, 0, i});
    double out = in;
    if (r.outcome == Outcome::served) out = *r.sync_end;
    // Two counts past the limit, so that the encoder surely reads it.
    if (r.outcome == Outcome::missed)
      out = *r.detection + (last_end - r.capture_position + 2 * counter.resolution()) / v;
    events.push_back({std::max(in, out), 1, i});
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.time != b.time ? a.time < b.time : a.order < b.order;
  });
  ObjectQueue queue(counter);
  int peak = 0;
  for (const auto& e : events) {
    auto& r = records[e.part];
    const auto now = reading(e.time);
    if (e.order == 0) {
      const double capture_time = r.detection.value_or(r.part.arrival);
      queue.add({r.part.id, r.part.type, r.capture_position, r.part.lateral, r.part.theta, reading(capture_time)});
      peak = std::max(peak, static_cast<int>(queue.entries().size()));
      continue;
    }
    if (r.outcome == Outcome::missed) {
      const double at = queue.position(*queue.find(r.part.id), now);
      r.reason += fmt::format("; passed the last window's end ({:.0f} mm) at {:.0f} mm", last_end / 1e-3, at / 1e-3);
    }
    queue.remove(r.part.id, r.outcome, r.reason, e.time, now);
    r.left_queue = e.time;
  }
  return peak;
}

}  // namespace

cell::WorkpieceConfig placed_workpiece(const sim::PlantConfig& plant, const StreamPart& part) {
  auto w = plant.workpiece;
  w.part = part.type;
  w.lateral = part.lateral;
  w.theta = part.theta;
  // The camera sees the library part's outline (as sim's reader sets it for a cell's own part).
  if (plant.vision_source == sim::VisionSource::camera && plant.parts) {
    const auto extent = plant.parts->get(part.type).extent_along(part.theta);
    w.length = extent.length_mm * 1e-3;
    w.leading_extent = extent.leading_mm * 1e-3;
  }
  return w;
}

PlacedCycle place_cycle(const LineScenario& line, const LineRobot& robot, const StreamPart& part) {
  PlacedCycle placed{robot.cell, 0.0};
  auto& s = placed.scenario;
  auto& camera = s.plant.camera;
  camera.station_x = -robot.base;
  auto& w = s.plant.workpiece;
  w = placed_workpiece(s.plant, part);
  const double tau = s.controller.timing.sample_period;
  // A whole number of samples, so the run's samples fall where the robot's do on the line.
  placed.time_offset = std::floor((part.arrival - kDetectionLead) / tau) * tau;
  const double local_arrival = part.arrival - placed.time_offset;
  const double v = line.belt_speed();
  w.start_x = camera.station_x + camera.detector_offset - w.leading_extent - v * local_arrival;
  // A robot downstream waits for the part to come: its run is longer by that travel.
  s.simulation.max_time += local_arrival + robot.base / v;
  return placed;
}

LineResult simulate_line(const LineScenario& line) {
  LineResult result;
  result.scenario = line;
  const auto stream = generate_stream(line.stream, line.belt_speed());
  const std::size_t robots = line.robots.size();
  std::vector<std::string> names;
  for (const auto& r : line.robots) names.push_back(r.name);
  std::vector<std::vector<Candidate>> candidates;
  std::vector<std::vector<Cycle>> cycles;
  std::vector<std::size_t> offered;  // record index of each part offered to the robots
  double camera_free_at = -std::numeric_limits<double>::infinity();
  std::size_t camera_part = 0;
  for (const auto& part : stream) {
    PartRecord record;
    record.part = part;
    record.outcome = Outcome::rejected;
    const auto& camera = line.robots.front().cell.plant;
    record.capture_position = camera.camera.detector_offset - camera.workpiece.leading_extent;
    if (!known_type(line, part.type)) {
      record.detection = part.arrival;
      record.reason = fmt::format("vision: \"{}\" is not in the parts library", part.type);
      result.parts.push_back(record);
      continue;
    }
    record.capture_position = camera.camera.detector_offset - placed_workpiece(camera, part).leading_extent;
    std::vector<Cycle> part_cycles{run_cycle(line, line.robots.front(), part)};
    ++result.cycles_simulated;
    record.detection = part_cycles.front().detection;
    record.observation = part_cycles.front().observation;
    // One camera: a part detected while it still analyses the one before is not analysed.
    if (record.detection && *record.detection < camera_free_at) {
      record.reason =
          fmt::format("vision: the camera was analysing part {} until {:.3f} s", camera_part, camera_free_at);
      result.parts.push_back(record);
      continue;
    }
    camera_free_at = record.observation.value_or(camera_free_at);
    camera_part = static_cast<std::size_t>(part.id);
    for (std::size_t r = 1; r < robots; ++r, ++result.cycles_simulated)
      part_cycles.push_back(run_cycle(line, line.robots[r], part));
    std::vector<Candidate> part_candidates;
    for (const auto& c : part_cycles) part_candidates.push_back(c.candidate);
    candidates.push_back(std::move(part_candidates));
    cycles.push_back(std::move(part_cycles));
    offered.push_back(result.parts.size());
    result.parts.push_back(record);
  }
  const auto decisions = allocate(candidates, names, line.allocation);
  result.robots.assign(robots, {});
  for (std::size_t i = 0; i < offered.size(); ++i) {
    auto& record = result.parts[offered[i]];
    const auto& d = decisions[i];
    record.reason = d.reason;
    record.outcome = Outcome::missed;
    if (!d.robot) continue;
    const auto& c = cycles[i][static_cast<std::size_t>(*d.robot)];
    record.outcome = Outcome::served;
    record.robot = d.robot;
    record.interception = c.interception;
    record.sync_start = c.sync_start;
    record.sync_end = c.sync_end;
    record.back_at_rest = c.back_at_rest;
    record.sync_error_rms = c.sync_error_rms;
    record.sync_error_max = c.sync_error_max;
    auto& figures = result.robots[static_cast<std::size_t>(*d.robot)];
    ++figures.parts_served;
    figures.busy += c.candidate.done_time - c.candidate.need_time;
    figures.synchronised += *c.sync_end - *c.sync_start;
    figures.returning += *c.back_at_rest - *c.sync_end;
    figures.sync_error_max = std::max(figures.sync_error_max, c.sync_error_max.value_or(0.0));
    if (c.peak_torques) {
      auto& peak = figures.peak_torques;
      if (!peak) peak.emplace();
      for (std::size_t j = 0; j < peak->size(); ++j) (*peak)[j] = std::max((*peak)[j], std::abs((*c.peak_torques)[j]));
    }
  }
  result.queue_peak = replay_queue(line, result.parts);
  for (const auto& r : result.parts)
    result.duration = std::max({result.duration, r.left_queue, r.back_at_rest.value_or(0.0)});
  return result;
}

}  // namespace workcell::line
