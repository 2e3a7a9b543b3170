#include "workcell/link/messages.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "text.hpp"

namespace workcell::link {

std::string_view to_string(MessageType type) {
  switch (type) {
    case MessageType::hello: return "hello";
    case MessageType::bye: return "bye";
    case MessageType::robot_config: return "robot_config";
    case MessageType::robot_state: return "robot_state";
    case MessageType::robot_command: return "robot_command";
    case MessageType::sensor_state: return "sensor_state";
    case MessageType::part_analysis: return "part_analysis";
    case MessageType::camera_frame: return "camera_frame";
    case MessageType::cell_truth: return "cell_truth";
  }
  return "unknown";
}

std::string describe(FaultCode code) {
  switch (code) {
    case FaultCode::none: return "no fault";
    case FaultCode::command_timeout: return "command timeout (no valid command in time)";
    case FaultCode::joint_limit: return "joint limit";
    case FaultCode::singularity: return "singularity";
    case FaultCode::servo: return "servo fault";
    case FaultCode::emergency_stop: return "emergency stop";
    case FaultCode::stop_requested: return "stop requested by the controller";
  }
  return fmt::format("robot-specific fault {:#06x}", static_cast<std::uint16_t>(code));
}

RefusalDetail RefusalDetail::of(std::string_view text) {
  RefusalDetail out;
  std::size_t length = 0;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t n = text_character_length(text, i);
    if (n == 0) {
      // A control character, or a byte that is no UTF-8: one byte of text in its place.
      const auto byte = static_cast<unsigned char>(text[i]);
      if (length == out.bytes.size()) break;
      out.bytes[length++] = byte < 0x80 ? ' ' : '?';
      ++i;
      continue;
    }
    if (out.bytes.size() - length < n) break;  // cut before a character that does not fit whole
    std::copy_n(text.begin() + static_cast<std::ptrdiff_t>(i), n,
                out.bytes.begin() + static_cast<std::ptrdiff_t>(length));
    length += n;
    i += n;
  }
  out.length = static_cast<std::uint8_t>(length);
  return out;
}

bool PartAnalysis::operator==(const PartAnalysis& o) const {
  return detection == o.detection && found == o.found && position == o.position && belt_counts == o.belt_counts &&
         theta == o.theta && symmetry == o.symmetry && identity.chars == o.identity.chars &&
         confidence == o.confidence && refusal == o.refusal && frames == o.frames && processing == o.processing &&
         matching == o.matching && refusal_detail == o.refusal_detail;
}

PartAnalysis part_analysis(const plant::FrameAnalysis& analysis, std::string_view refusal_detail,
                           std::uint32_t detection) {
  PartAnalysis out;
  out.detection = detection;
  out.found = analysis.found;
  out.position = {analysis.position.x(), analysis.position.y(), analysis.position.z()};
  out.belt_counts = analysis.belt_counts;
  out.theta = analysis.theta;
  out.symmetry = analysis.symmetry;
  out.identity = analysis.identity;
  out.confidence = analysis.confidence;
  out.refusal = analysis.refusal;
  out.frames = static_cast<std::uint16_t>(std::clamp(analysis.frames, 0, 0xFFFF));
  const std::size_t n = std::min(analysis.processing.size(), out.processing.size());
  std::copy_n(analysis.processing.begin(), n, out.processing.begin());
  out.matching = analysis.matching;
  out.refusal_detail = RefusalDetail::of(refusal_detail);
  return out;
}

plant::FrameAnalysis frame_analysis(const PartAnalysis& message) {
  plant::FrameAnalysis out;
  out.found = message.found;
  out.position = Vec3(message.position[0], message.position[1], message.position[2]);
  out.belt_counts = message.belt_counts;
  out.theta = message.theta;
  out.symmetry = message.symmetry;
  out.identity = message.identity;
  out.confidence = message.confidence;
  out.refusal = message.refusal;
  out.frames = message.frames;
  const int n = std::min<int>(message.frames, kMaxFrames);
  out.processing.assign(message.processing.begin(), message.processing.begin() + n);
  out.matching = message.matching;
  return out;
}

}  // namespace workcell::link
