#include "workcell/dds/messages.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <optional>

namespace workcell::dds {

namespace {

workcell_dds_Vec3Msg to_message(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 from_message(const workcell_dds_Vec3Msg& m) { return {m.x, m.y, m.z}; }

void copy_name(const plant::PartName& name, char (&out)[32]) {
  static_assert(sizeof(out) == sizeof(name.chars));
  std::copy(name.chars.begin(), name.chars.end(), out);
}
plant::PartName name_of(const char (&chars)[32]) {
  plant::PartName name;
  std::copy(std::begin(chars), std::end(chars) - 1, name.chars.begin());  // always NUL-terminated
  return name;
}

constexpr std::int32_t kLastRefusal = static_cast<std::int32_t>(vision::RefusalReason::no_part);
constexpr std::int32_t kMaxFrames = control::Observation::kMaxFrames;
static_assert(kMaxFrames == sizeof(workcell_dds_FrameAnalysisMsg{}.processing) / sizeof(double));

workcell_dds_FrameAnalysisMsg to_message(const plant::FrameAnalysis& a) {
  workcell_dds_FrameAnalysisMsg m{};
  m.found = a.found;
  m.position = to_message(a.position);
  m.belt_counts = a.belt_counts;
  m.theta = a.theta;
  m.symmetry = a.symmetry;
  copy_name(a.identity, m.identity);
  m.confidence = a.confidence;
  m.refusal = static_cast<std::int32_t>(a.refusal);
  m.frames = a.frames;
  const auto n = std::min<std::size_t>(a.processing.size(), kMaxFrames);
  std::copy_n(a.processing.begin(), n, m.processing);
  m.matching = a.matching;
  return m;
}

bool from_message(const workcell_dds_FrameAnalysisMsg& m, plant::FrameAnalysis& out) {
  if (m.refusal < 0 || m.refusal > kLastRefusal || m.frames < 1 || m.frames > kMaxFrames) return false;
  out.found = m.found;
  out.position = from_message(m.position);
  out.belt_counts = m.belt_counts;
  out.theta = m.theta;
  out.symmetry = m.symmetry;
  out.identity = name_of(m.identity);
  out.confidence = m.confidence;
  out.refusal = static_cast<vision::RefusalReason>(m.refusal);
  out.frames = m.frames;
  out.processing.assign(m.processing, m.processing + m.frames);
  out.matching = m.matching;
  return true;
}

}  // namespace

workcell_dds_FeedbackSampleMsg to_message(const control::Stamped<control::FeedbackSample>& s) {
  workcell_dds_FeedbackSampleMsg m{};
  m.time = s.time;
  m.sequence_number = s.sequence;
  m.measured_at = s.value.measured_at;
  m.error = s.value.error;
  m.output = s.value.output;
  m.actual = to_message(s.value.actual);
  m.active = s.value.active;
  return m;
}

bool from_message(const workcell_dds_FeedbackSampleMsg& m, control::Stamped<control::FeedbackSample>& out) {
  out.time = m.time;
  out.sequence = m.sequence_number;
  out.value.measured_at = m.measured_at;
  out.value.error = m.error;
  out.value.output = m.output;
  out.value.actual = from_message(m.actual);
  out.value.active = m.active;
  return true;
}

workcell_dds_CounterSampleMsg to_message(const control::Stamped<control::CounterSample>& s) {
  workcell_dds_CounterSampleMsg m{};
  m.time = s.time;
  m.sequence_number = s.sequence;
  m.release = s.value.release;
  std::copy(s.value.registers.begin(), s.value.registers.end(), m.registers);
  std::copy(s.value.preset_angles.begin(), s.value.preset_angles.end(), m.preset_angles);
  return m;
}

bool from_message(const workcell_dds_CounterSampleMsg& m, control::Stamped<control::CounterSample>& out) {
  if (m.release < 0) return false;
  out.time = m.time;
  out.sequence = m.sequence_number;
  out.value.release = m.release;
  std::copy(std::begin(m.registers), std::end(m.registers), out.value.registers.begin());
  std::copy(std::begin(m.preset_angles), std::end(m.preset_angles), out.value.preset_angles.begin());
  return true;
}

workcell_dds_CycleStatusMsg to_message(const control::Stamped<control::CycleStatus>& s) {
  workcell_dds_CycleStatusMsg m{};
  m.time = s.time;
  m.sequence_number = s.sequence;
  m.phase = static_cast<std::int32_t>(s.value.phase);
  m.command = to_message(s.value.command);
  m.command_rotation = s.value.command_rotation;
  m.has_part = s.value.part.has_value();
  if (s.value.part) m.part = to_message(*s.value.part);
  m.belt_speed = s.value.belt_speed;
  m.belt_innovation = s.value.belt_innovation;
  return m;
}

bool from_message(const workcell_dds_CycleStatusMsg& m, control::Stamped<control::CycleStatus>& out) {
  // aborted is CyclePhase's last enumerator
  if (m.phase < 0 || m.phase > static_cast<std::int32_t>(control::CyclePhase::aborted)) return false;
  out.time = m.time;
  out.sequence = m.sequence_number;
  out.value.phase = static_cast<control::CyclePhase>(m.phase);
  out.value.command = from_message(m.command);
  out.value.command_rotation = m.command_rotation;
  out.value.part.reset();
  if (m.has_part) out.value.part = from_message(m.part);
  out.value.belt_speed = m.belt_speed;
  out.value.belt_innovation = m.belt_innovation;
  return true;
}

workcell_dds_CameraSampleMsg to_message(const control::Stamped<control::CameraSample>& s) {
  workcell_dds_CameraSampleMsg m{};
  m.time = s.time;
  m.sequence_number = s.sequence;
  m.belt_counts = s.value.belt_counts;
  m.resolution = s.value.resolution;
  m.has_detection = s.value.detection.has_value();
  if (s.value.detection) {
    m.detection_time = s.value.detection->time;
    m.detection_belt_position = s.value.detection->belt_position;
  }
  m.has_analysis = s.value.analysis.has_value();
  if (s.value.analysis) m.analysis = to_message(*s.value.analysis);
  return m;
}

bool from_message(const workcell_dds_CameraSampleMsg& m, control::Stamped<control::CameraSample>& out) {
  std::optional<plant::FrameAnalysis> analysis;
  if (m.has_analysis && !from_message(m.analysis, analysis.emplace())) return false;
  out.time = m.time;
  out.sequence = m.sequence_number;
  out.value.belt_counts = m.belt_counts;
  out.value.resolution = m.resolution;
  out.value.detection.reset();
  if (m.has_detection)
    out.value.detection = plant::CameraPort::DetectorEvent{m.detection_time, m.detection_belt_position};
  out.value.analysis = std::move(analysis);
  return true;
}

workcell_dds_VisionProgressMsg to_message(const control::Stamped<control::VisionProgress>& s) {
  workcell_dds_VisionProgressMsg m{};
  m.time = s.time;
  m.sequence_number = s.sequence;
  m.through_sample = s.value.through_sample;
  if (!s.value.report) return m;
  const auto& r = *s.value.report;
  m.report_time = r.time;
  m.report_sequence = r.sequence;
  m.stage = static_cast<std::int32_t>(r.value.stage);
  m.detect_time = r.value.detect_time;
  m.frames_taken = r.value.frames_taken;
  m.frames_needed = r.value.frames_needed;
  m.has_observation = r.value.observation.has_value();
  if (const auto& o = r.value.observation) {
    m.observation.position = to_message(o->position);
    m.observation.belt_counts = o->belt_counts;
    m.observation.capture_time = o->capture_time;
    m.observation.theta = o->theta;
    m.observation.symmetry = o->symmetry;
    copy_name(o->identity, m.observation.identity);
    m.observation.confidence = o->confidence;
    m.observation.frames = o->frames;
  }
  m.refusal = static_cast<std::int32_t>(r.value.refusal);
  return m;
}

bool from_message(const workcell_dds_VisionProgressMsg& m, control::Stamped<control::VisionProgress>& out) {
  using Stage = control::VisionReport::Stage;
  if (m.report_sequence > 0 &&
      (m.stage < 0 || m.stage > static_cast<std::int32_t>(Stage::refused) || m.refusal < 0 || m.refusal > kLastRefusal))
    return false;
  out.time = m.time;
  out.sequence = m.sequence_number;
  out.value.through_sample = m.through_sample;
  out.value.report.reset();
  if (m.report_sequence == 0) return true;
  auto& r = out.value.report.emplace();
  r.time = m.report_time;
  r.sequence = m.report_sequence;
  r.value.stage = static_cast<Stage>(m.stage);
  r.value.detect_time = m.detect_time;
  r.value.frames_taken = m.frames_taken;
  r.value.frames_needed = m.frames_needed;
  if (m.has_observation) {
    const auto& o = m.observation;
    r.value.observation =
        control::Observation{from_message(o.position), o.belt_counts, o.capture_time, o.theta, o.symmetry,
                             name_of(o.identity),      o.confidence,  o.frames};
  }
  r.value.refusal = static_cast<vision::RefusalReason>(m.refusal);
  return true;
}

}  // namespace workcell::dds
