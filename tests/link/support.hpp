#pragma once
// For the link's tests: a message of every type with every field set, and packets built byte by
// byte from docs/protocol.md with a CRC-32 computed here, independently of the link and of zlib.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "workcell/link/messages.hpp"
#include "workcell/link/wire.hpp"

namespace workcell::link::test {

// Bitwise CRC-32 (reflected polynomial 0xEDB88320, initial and final XOR ~0).
inline std::uint32_t reference_crc32(const std::vector<std::byte>& bytes, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= std::to_integer<std::uint32_t>(bytes[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ ((crc & 1u) ? 0xEDB88320u : 0u);
  }
  return ~crc;
}

// Little-endian bytes appended one field at a time.
struct Bytes {
  std::vector<std::byte> data;
  Bytes& u(std::uint64_t value, int n) {
    for (int i = 0; i < n; ++i) data.push_back(static_cast<std::byte>(value >> (8 * i)));
    return *this;
  }
  Bytes& u8(std::uint64_t v) { return u(v, 1); }
  Bytes& u16(std::uint64_t v) { return u(v, 2); }
  Bytes& u32(std::uint64_t v) { return u(v, 4); }
  Bytes& u64(std::uint64_t v) { return u(v, 8); }
  Bytes& f64(double v) { return u64(std::bit_cast<std::uint64_t>(v)); }
  Bytes& text(std::string_view s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) u8(i < s.size() ? static_cast<unsigned char>(s[i]) : 0);
    return *this;
  }
};

// Header + payload + CRC, as docs/protocol.md lays them out.
inline std::vector<std::byte> seal(std::uint16_t type, const std::vector<std::byte>& payload,
                                   std::uint32_t sequence = 7, std::uint16_t version = kProtocolVersion,
                                   std::uint16_t reserved = 0) {
  Bytes b;
  b.text("WCLK", 4).u16(version).u16(type).u16(payload.size()).u16(reserved);
  b.u32(sequence).u64(123456789).u32(5);
  b.data.insert(b.data.end(), payload.begin(), payload.end());
  b.u32(reference_crc32(b.data, b.data.size()));
  return b.data;
}

// Recomputes the CRC after a test changed a packet's bytes.
inline void reseal(std::vector<std::byte>& packet) {
  const std::size_t n = packet.size() - kChecksumBytes;
  const std::uint32_t crc = reference_crc32(packet, n);
  for (std::size_t i = 0; i < 4; ++i) packet[n + i] = static_cast<std::byte>(crc >> (8 * i));
}

inline std::vector<std::byte> encoded(const Message& message, Stamp stamp = {7, 123456789, 5}) {
  std::vector<std::byte> out(kMaxPacketBytes);
  out.resize(encode(stamp, message, out));
  return out;
}

inline RobotConfig sample_config() {
  return {.quantum = 1e-4,
          .sample_period = 0.0288,
          .max_increment = 0.01,
          .rotation_quantum = 1.7453292519943296e-05,
          .max_rotation_increment = 0.09047786842338604,
          .preset_angles = {0.0, -1.5707963267948966, 1.5707963267948966, 0.0, 0.7853981633974483, -0.25},
          .command_timeout_periods = 3};
}

inline RobotState sample_state() {
  return {.cycle = 0x1'0000'0002,
          .sample_time_ns = 987654321012,
          .ready = true,
          .holding = false,
          .fault = false,
          .command_timeout = false,
          .fault_code = FaultCode::none,
          .command_result = CommandResult::applied,
          .joint_registers = {0, 1, 0x7FFF, 0x8000, 0xFFFE, 0xFFFF},
          .applied_command_sequence = 0xFFFF'FFF0};
}

inline RobotCommand sample_command() {
  return {.state_sequence = 42,
          .counts = {{100, -200, 0x7FFF'FFFF}, -1500},
          .hold = false,
          .stop = false,
          .send_config = true};
}

inline SensorState sample_sensor() {
  return {.sample_time_ns = 5'000'000'000,
          .belt_counts = -1234567890123,
          .resolution = 2.5e-5,
          .detections = 3,
          .detection_time_ns = 4'990'000'000,
          .detection_belt_position = 1.25};
}

// plant::PartName::of without plant's library: the corpus generator (fuzz/) links only the codec.
inline plant::PartName name(std::string_view text) {
  plant::PartName out;
  std::copy_n(text.begin(), std::min(text.size(), out.chars.size() - 1), out.chars.begin());
  return out;
}

inline PartAnalysis sample_part(int frames = 3) {
  PartAnalysis m;
  m.detection = 3;
  m.found = true;
  m.position = {0.5, -0.125, 0.03};
  m.belt_counts = 40000;
  m.theta = 0.7;
  m.symmetry = 3.141592653589793;
  m.identity = name("bracket-L");
  m.confidence = 0.93;
  m.refusal = vision::RefusalReason::no_part;
  m.frames = static_cast<std::uint16_t>(frames);
  for (int i = 0; i < frames; ++i) m.processing[i] = 0.004 + 0.001 * i;
  m.matching = 0.012;
  m.refusal_detail = RefusalDetail::of("area 1234 mm² exceeds that of every library part");
  return m;
}

inline CameraFrame sample_frame() {
  CameraFrame m{.detection = 3, .index = 63, .capture_time_ns = 77, .belt_counts = -5, .bits = {}};
  for (std::size_t i = 0; i < m.bits.size(); ++i) m.bits[i] = static_cast<std::uint8_t>(i * 37 + 11);
  return m;
}

// Every type, and the variants of each that take other paths through the decoder.
inline std::vector<Message> every_message() {
  RobotState timed_out = sample_state();
  timed_out.ready = false, timed_out.holding = true, timed_out.fault = true, timed_out.command_timeout = true;
  timed_out.fault_code = FaultCode::command_timeout, timed_out.command_result = CommandResult::not_ready;
  const RobotCommand hold{
      .state_sequence = 0xFFFF'FFFF, .counts = {}, .hold = true, .stop = false, .send_config = false};
  PartAnalysis refused = sample_part(1);
  refused.found = false, refused.identity = name(""), refused.confidence = 0, refused.symmetry = 0;
  refused.refusal = vision::RefusalReason::parts_touching;
  refused.refusal_detail = RefusalDetail::of(std::string(300, 'r'));
  return {Hello{Role::sensor},
          Bye{Bye::Reason::timeout},
          sample_config(),
          sample_state(),
          timed_out,
          sample_command(),
          hold,
          sample_sensor(),
          sample_part(),
          sample_part(kMaxFrames),
          refused,
          sample_frame()};
}

// The seed corpus's file for every_message()[index] (fuzz/corpus/link).
inline std::string corpus_file_name(std::size_t index, const Message& message) {
  const MessageType type = std::visit([](const auto& m) { return m.kType; }, message);
  std::string name(1, static_cast<char>('0' + index / 10 % 10));
  name.append(1, static_cast<char>('0' + index % 10)).append("-").append(to_string(type)).append(".bin");
  return name;
}

}  // namespace workcell::link::test
