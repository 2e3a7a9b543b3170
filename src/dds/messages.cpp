#include "workcell/dds/messages.hpp"

#include <algorithm>
#include <cstdint>

namespace workcell::dds {

namespace {

workcell_dds_Vec3Msg to_message(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 from_message(const workcell_dds_Vec3Msg& m) { return {m.x, m.y, m.z}; }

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
  m.has_part = s.value.part.has_value();
  if (s.value.part) m.part = to_message(*s.value.part);
  m.belt_speed = s.value.belt_speed;
  return m;
}

bool from_message(const workcell_dds_CycleStatusMsg& m, control::Stamped<control::CycleStatus>& out) {
  // aborted is CyclePhase's last enumerator
  if (m.phase < 0 || m.phase > static_cast<std::int32_t>(control::CyclePhase::aborted)) return false;
  out.time = m.time;
  out.sequence = m.sequence_number;
  out.value.phase = static_cast<control::CyclePhase>(m.phase);
  out.value.command = from_message(m.command);
  out.value.part.reset();
  if (m.has_part) out.value.part = from_message(m.part);
  out.value.belt_speed = m.belt_speed;
  return true;
}

}  // namespace workcell::dds
