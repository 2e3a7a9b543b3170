#include "workcell/sim/output.hpp"

#include <fmt/format.h>

#include <cmath>

namespace workcell::sim {

void write_trace_csv(const Trace& trace, std::ostream& out) {
  std::string line = "time_s,phase";
  for (const auto& c : trace.columns) line += "," + c;
  out << line << '\n';
  for (const auto& r : trace.rows) {
    line = fmt::format("{:.4f},{}", r.time, r.phase);
    for (double v : r.values) fmt::format_to(std::back_inserter(line), ",{:.4f}", v);
    out << line << '\n';
  }
}

namespace {
// Six decimals (a nanometre in mm, a microsecond in s): no binary noise like 28.800000000000004.
double num(double v) { return std::isfinite(v) ? std::round(v * 1e6) / 1e6 : v; }
nlohmann::ordered_json mm3(const Vec3& v) { return {num(v.x() * 1e3), num(v.y() * 1e3), num(v.z() * 1e3)}; }
template <class T>
nlohmann::ordered_json or_null(const std::optional<T>& v, double scale = 1.0) {
  return v ? nlohmann::ordered_json(num(*v * scale)) : nlohmann::ordered_json(nullptr);
}
}  // namespace

nlohmann::ordered_json summary_json(const RunResult& run) {
  const auto& s = run.summary;
  const auto& sc = run.scenario;
  nlohmann::ordered_json j;
  j["scenario"] = sc.name;
  j["source"] = sc.source;
  j["status"] = s.status;
  if (!s.reason.empty()) j["reason"] = s.reason;
  j["model"] = s.model;
  nlohmann::ordered_json params;
  for (const auto& [k, v] : s.model_parameters) params[k] = num(v);
  const auto& path = sc.controller.path;
  params["delays"] = path.delays == control::PathConfig::Delays::compensated ? "compensated" : "ignored";
  if (path.model->elliptical) params["solver"] = planning::to_string(path.settings.solver);
  j["parameters"] = params;
  if (s.interception_time) {
    const auto& p = *s.interception_point;
    j["interception"] = {{"time_s", num(*s.interception_time)},
                         {"x_mm", num(p.x() * 1e3)},
                         {"y_mm", num(p.y() * 1e3)},
                         {"z_mm", num(p.z() * 1e3)}};
  } else {
    j["interception"] = nullptr;
  }
  j["sync_start_time_s"] = or_null(s.sync_start_time);
  j["sync_end_time_s"] = or_null(s.sync_end_time);
  j["productive_space_mm"] = or_null(s.productive_space, 1e3);
  j["settling_time_s"] = num(s.settling_time);
  if (s.sync_error) {
    const auto& e = *s.sync_error;
    j["sync_error_mm"] = {{"component", "x"},
                          {"from_time_s", num(*s.sync_start_time + s.settling_time)},
                          {"samples", e.samples},
                          {"max", num(e.max * 1e3)},
                          {"rms", num(e.rms * 1e3)},
                          {"mean", num(e.mean * 1e3)},
                          {"peak_to_peak", num(e.peak_to_peak * 1e3)},
                          {"final", num(e.final * 1e3)}};
  } else {
    j["sync_error_mm"] = nullptr;
  }
  j["detect_time_s"] = or_null(s.detect_time);
  j["observation_time_s"] = or_null(s.observation_time);
  if (s.observation) {
    const auto& o = *s.observation;
    j["observation"] = {{"identity", o.identity.view()},
                        {"confidence", num(o.confidence)},
                        {"frames", o.frames},
                        {"capture_time_s", num(o.capture_time)},
                        {"x_mm", num(o.position.x() * 1e3)},
                        {"y_mm", num(o.position.y() * 1e3)},
                        {"theta_deg", num(o.theta * 180.0 / 3.14159265358979323846)},
                        {"error_x_mm", num((o.position.x() - s.true_target_at_capture.x()) * 1e3)},
                        {"error_y_mm", num((o.position.y() - s.true_target_at_capture.y()) * 1e3)}};
  }
  j["departure_time_s"] = or_null(s.departure_time);
  j["wait_time_s"] = s.departure_time && s.observation_time
                         ? nlohmann::ordered_json(num(*s.departure_time - *s.observation_time))
                         : nlohmann::ordered_json(nullptr);
  j["cycle_time_s"] = or_null(s.cycle_time);
  j["camera"] = {{"frames", s.frames}, {"frame_time_left_ms", num(s.frame_time_left * 1e3)}};
  if (s.torques) {
    const auto& t = *s.torques;
    nlohmann::ordered_json peaks = nlohmann::ordered_json::array();
    for (double p : t.peak) peaks.push_back(num(p));
    j["joint_torques_nm"] = {{"method", "joint counters, 5-point differentiation, Newton-Euler (4.4.2)"},
                             {"joint1_transient", num(t.joint1_transient)},
                             {"window_s", {num(t.window_from), num(t.window_to)}},
                             {"peak", peaks}};
  }
  if (s.drift) {
    // The wrist camera's measurement (appendix I.5), present only with a wrist camera.
    const auto& d = *s.drift;
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    nlohmann::ordered_json drift = {{"aim_time_s", or_null(d.aim_time)}, {"frame_time_s", or_null(d.frame_time)}};
    if (d.strobe_not_ready) drift["result"] = "the strobe had not recharged";
    if (d.estimate) {
      const auto& e = *d.estimate;
      drift["result"] = vision::describe(e.refusal);
      if (e.ok()) {
        drift["translation_mm"] = {num(e.translation_mm.x()), num(e.translation_mm.y())};
        drift["rotation_deg"] = num(e.rotation_rad * kDeg);
        drift["effector_rotation_deg"] = num(*d.effector_rotation * kDeg);
      }
    }
    drift["corrected"] = sc.controller.drift && sc.controller.drift->apply && d.estimate && d.estimate->ok();
    j["drift"] = drift;
  }
  j["clipped_samples"] = s.clipped_samples;
  // Only a run longer than output.trace_rows samples has its trace thinned, and says so.
  if (run.trace.sample_stride > 1)
    j["trace"] = {{"rows", run.trace.rows.size()}, {"sample_stride", run.trace.sample_stride}};
  const auto& mc = sc.plant.motion_controller;
  const auto& timing = sc.controller.timing;
  const auto& cycle = sc.controller.cycle;
  j["timing"] = {{"controller_sample_period_ms", num(timing.sample_period * 1e3)},
                 {"controller_preparatory_delay_ms", num(timing.preparatory_delay * 1e3)},
                 {"controller_total_delay_ms", num(timing.total_delay * 1e3)},
                 {"plant_preparatory_delay_ms", num(mc.preparatory_delay * 1e3)},
                 {"plant_total_delay_ms", num((mc.preparatory_delay + mc.sample_period) * 1e3)},
                 {"alter_quantum_mm", num(mc.quantum * 1e3)},
                 {"fine_step_ms", num(s.fine_step * 1e3)}};
  j["scheme"] = static_cast<int>(cycle.scheme);
  if (cycle.scheme != control::ControlScheme::home_intercept) j["waiting_position_mm"] = mm3(cycle.waiting_position);
  j["home_mm"] = mm3(cycle.home);
  j["envelope_mm"] = {{"upstream_limit", num(cycle.envelope.upstream_limit * 1e3)},
                      {"downstream_limit", num(cycle.envelope.downstream_limit * 1e3)}};
  return j;
}

}  // namespace workcell::sim
