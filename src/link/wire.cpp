#include "workcell/link/wire.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <limits>
#include <type_traits>

#include "text.hpp"

namespace workcell::link {
namespace {

constexpr std::size_t kPayloadLengthOffset = 8;

// RefusalReason's wire codes, fixed here rather than taken from the enumerators' order in vision.
constexpr std::array<vision::RefusalReason, 5> kRefusalCodes{
    vision::RefusalReason::touches_window_edge, vision::RefusalReason::parts_touching, vision::RefusalReason::too_noisy,
    vision::RefusalReason::incomplete, vision::RefusalReason::no_part};
constexpr std::uint16_t kNoRefusalCode = 0xFFFF;

std::uint16_t refusal_code(vision::RefusalReason reason) {
  const auto it = std::find(kRefusalCodes.begin(), kRefusalCodes.end(), reason);
  return it == kRefusalCodes.end() ? kNoRefusalCode : static_cast<std::uint16_t>(it - kRefusalCodes.begin());
}

template <class T>
concept Integer = std::integral<T> && !std::same_as<T, bool>;

// Writes little-endian fields; past the end of `out` it writes nothing and remembers the overrun.
class Writer {
 public:
  explicit Writer(std::span<std::byte> out) : out_(out) {}

  template <Integer T>
  void operator()(const T& value) {
    put(static_cast<std::make_unsigned_t<T>>(value), sizeof(T));
  }
  void operator()(const double& value) { put(std::bit_cast<std::uint64_t>(value), sizeof(double)); }
  template <class E>
  requires std::is_enum_v<E>
  void operator()(const E& value) { (*this)(static_cast<std::underlying_type_t<E>>(value)); }
  void operator()(const vision::RefusalReason& reason) { (*this)(refusal_code(reason)); }
  template <class T, std::size_t N>
  void operator()(const std::array<T, N>& values) {
    for (const T& v : values) (*this)(v);
  }
  // Booleans as the low bits of a u16, the first as bit 0.
  template <class... B>
  void flags(const B&... bits) {
    std::uint16_t word = 0;
    int bit = 0;
    ((word = static_cast<std::uint16_t>(word | (bits ? 1u << bit : 0u)), ++bit), ...);
    (*this)(word);
  }
  // A count that bounds the entries after it: decode refuses it above `limit`.
  void count(const std::uint16_t& n, int /*limit*/) { (*this)(n); }
  template <std::size_t N>
  void bytes(const std::array<char, N>& text, std::size_t n) {
    for (std::size_t i = 0; i < std::min(n, N); ++i) (*this)(text[i]);
  }

  std::size_t size() const { return position_; }
  bool overrun() const { return overrun_; }

 private:
  void put(std::uint64_t value, std::size_t n) {
    if (overrun_ || out_.size() - position_ < n) {
      overrun_ = true;
      return;
    }
    for (std::size_t i = 0; i < n; ++i) out_[position_++] = static_cast<std::byte>(value >> (8 * i));
  }

  std::span<std::byte> out_;
  std::size_t position_ = 0;
  bool overrun_ = false;
};

// Reads what Writer writes. Past the end it reads zeros and remembers the overrun; a value no field
// can hold (unknown flag bits, an unknown refusal code, a count above its limit) is remembered too.
class Reader {
 public:
  explicit Reader(std::span<const std::byte> in) : in_(in) {}

  template <Integer T>
  void operator()(T& value) {
    value = static_cast<T>(static_cast<std::make_unsigned_t<T>>(get(sizeof(T))));
  }
  void operator()(double& value) { value = std::bit_cast<double>(get(sizeof(double))); }
  template <class E>
  requires std::is_enum_v<E>
  void operator()(E& value) { value = static_cast<E>(static_cast<std::underlying_type_t<E>>(get(sizeof(E)))); }
  void operator()(vision::RefusalReason& reason) {
    std::uint16_t code = 0;
    (*this)(code);
    if (code < kRefusalCodes.size())
      reason = kRefusalCodes[code];
    else
      out_of_range_ = true;
  }
  template <class T, std::size_t N>
  void operator()(std::array<T, N>& values) {
    for (T& v : values) (*this)(v);
  }
  template <class... B>
  void flags(B&... bits) {
    std::uint16_t word = 0;
    (*this)(word);
    int bit = 0;
    ((bits = ((word >> bit) & 1u) != 0, ++bit), ...);
    if (word >> sizeof...(B) != 0) out_of_range_ = true;
  }
  void count(std::uint16_t& n, int limit) {
    (*this)(n);
    if (n > limit) out_of_range_ = true;
  }
  template <std::size_t N>
  void bytes(std::array<char, N>& text, std::size_t n) {
    for (std::size_t i = 0; i < std::min(n, N); ++i) (*this)(text[i]);
  }

  bool overrun() const { return overrun_; }
  bool exhausted() const { return position_ == in_.size(); }
  bool out_of_range() const { return out_of_range_; }

 private:
  std::uint64_t get(std::size_t n) {
    if (overrun_ || in_.size() - position_ < n) {
      overrun_ = true;
      return 0;
    }
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < n; ++i) value |= std::to_integer<std::uint64_t>(in_[position_++]) << (8 * i);
    return value;
  }

  std::span<const std::byte> in_;
  std::size_t position_ = 0;
  bool overrun_ = false;
  bool out_of_range_ = false;
};

// Each message's payload, field by field, in wire order (docs/protocol.md): one list for the
// Writer (M const) and the Reader.
template <class M, class T>
concept Is = std::same_as<std::remove_const_t<M>, T>;

template <class Io, Is<Hello> M>
void fields(Io& io, M& m) {
  io(m.role);
}
template <class Io, Is<Bye> M>
void fields(Io& io, M& m) {
  io(m.reason);
}
template <class Io, Is<RobotConfig> M>
void fields(Io& io, M& m) {
  io(m.quantum), io(m.sample_period), io(m.max_increment), io(m.rotation_quantum), io(m.max_rotation_increment),
      io(m.preset_angles), io(m.command_timeout_periods);
}
template <class Io, Is<RobotState> M>
void fields(Io& io, M& m) {
  io(m.cycle), io(m.sample_time_ns);
  io.flags(m.ready, m.holding, m.fault, m.command_timeout);
  io(m.fault_code), io(m.command_result), io(m.joint_registers), io(m.applied_command_sequence);
}
template <class Io, Is<RobotCommand> M>
void fields(Io& io, M& m) {
  io(m.state_sequence);
  io.flags(m.hold, m.stop, m.send_config);
  io(m.counts.position), io(m.counts.rotation);
}
template <class Io, Is<SensorState> M>
void fields(Io& io, M& m) {
  io(m.sample_time_ns), io(m.belt_counts), io(m.resolution), io(m.detections), io(m.detection_time_ns),
      io(m.detection_belt_position);
}
template <class Io, Is<PartAnalysis> M>
void fields(Io& io, M& m) {
  io(m.detection);
  io.flags(m.found);
  io(m.position), io(m.belt_counts), io(m.theta), io(m.symmetry), io(m.identity.chars), io(m.confidence), io(m.refusal),
      io(m.matching);
  io.count(m.frames, kMaxFrames);
  for (int i = 0; i < std::min<int>(m.frames, kMaxFrames); ++i) io(m.processing[i]);
  io(m.refusal_detail.length);
  io.bytes(m.refusal_detail.bytes, m.refusal_detail.length);
}
static_assert(kMaxPayloadBytes == 4 + 2 + 8 + 8 + kFrameBytes, "CameraFrame's payload is the largest");
template <class Io, Is<CellTruth> M>
void fields(Io& io, M& m) {
  io(m.sample_time_ns), io(m.belt_position), io(m.belt_speed), io(m.part_target), io(m.effector), io(m.part_theta),
      io(m.effector_rotation);
}
template <class Io, Is<CameraFrame> M>
void fields(Io& io, M& m) {
  io(m.detection), io(m.index), io(m.capture_time_ns), io(m.belt_counts), io(m.bits);
}

bool finite(std::same_as<double> auto... values) { return (std::isfinite(values) && ...); }
template <std::size_t N>
bool finite(const std::array<double, N>& values, std::size_t n = N) {
  return std::all_of(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(std::min(n, N)),
                     [](double v) { return std::isfinite(v); });
}

// A name NUL-padded to its array: some text, then zeros only, at least one.
bool is_padded_text(const std::array<char, 32>& chars) {
  const auto end = std::find(chars.begin(), chars.end(), '\0');
  if (end == chars.end() || !std::all_of(end, chars.end(), [](char c) { return c == '\0'; })) return false;
  return is_text({chars.data(), static_cast<std::size_t>(end - chars.begin())});
}

template <class M>
std::size_t encode_message(const Stamp& stamp, const M& message, std::span<std::byte> out) {
  if (stamp.sequence == 0 || validate(message) != DecodeStatus::ok) return 0;
  Writer writer(out);
  writer(kMagic);
  writer(kProtocolVersion), writer(M::kType);
  writer(std::uint16_t{0});  // payload length, set below
  writer(std::uint16_t{0});  // reserved
  writer(stamp.sequence), writer(stamp.sender_time_ns), writer(stamp.echo_sequence);
  fields(writer, message);
  if (writer.overrun()) return 0;
  const auto payload = static_cast<std::uint16_t>(writer.size() - kHeaderBytes);
  Writer(out.subspan(kPayloadLengthOffset, 2))(payload);
  writer(checksum(out.first(writer.size())));
  return writer.overrun() ? 0 : writer.size();
}

template <class M>
DecodeStatus decode_payload(std::span<const std::byte> payload, Message& out) {
  M& message = out.emplace<M>();
  Reader reader(payload);
  fields(reader, message);
  if (reader.out_of_range()) return DecodeStatus::out_of_range;
  if (reader.overrun() || !reader.exhausted()) return DecodeStatus::bad_payload_length;
  return validate(message);
}

}  // namespace

std::string_view to_string(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::too_short: return "too short";
    case DecodeStatus::bad_magic: return "bad magic";
    case DecodeStatus::wrong_version: return "wrong protocol version";
    case DecodeStatus::length_mismatch: return "size does not match the payload length";
    case DecodeStatus::bad_checksum: return "bad checksum";
    case DecodeStatus::bad_header: return "bad header";
    case DecodeStatus::unknown_type: return "unknown message type";
    case DecodeStatus::bad_payload_length: return "payload length wrong for the message type";
    case DecodeStatus::non_finite: return "non-finite value";
    case DecodeStatus::out_of_range: return "value out of range";
    case DecodeStatus::bad_text: return "bad text";
  }
  return "unknown";
}

std::uint32_t checksum(std::span<const std::byte> bytes) {
  return static_cast<std::uint32_t>(
      crc32_z(crc32_z(0, nullptr, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

DecodeStatus validate(const Hello& m) {
  const bool known = m.role == Role::robot || m.role == Role::sensor || m.role == Role::controller;
  return known ? DecodeStatus::ok : DecodeStatus::out_of_range;
}

DecodeStatus validate(const Bye& m) {
  return static_cast<std::uint16_t>(m.reason) <= static_cast<std::uint16_t>(Bye::Reason::timeout)
             ? DecodeStatus::ok
             : DecodeStatus::out_of_range;
}

DecodeStatus validate(const RobotConfig& m) {
  if (!finite(m.quantum, m.sample_period, m.max_increment, m.rotation_quantum, m.max_rotation_increment) ||
      !finite(m.preset_angles))
    return DecodeStatus::non_finite;
  if (m.quantum <= 0 || m.sample_period <= 0 || m.max_increment <= 0 || m.rotation_quantum <= 0 ||
      m.max_rotation_increment <= 0 || m.command_timeout_periods == 0)
    return DecodeStatus::out_of_range;
  return DecodeStatus::ok;
}

DecodeStatus validate(const RobotState& m) {
  const auto fault = static_cast<std::uint16_t>(m.fault_code);
  const bool known_fault =
      fault <= static_cast<std::uint16_t>(FaultCode::stop_requested) || fault >= kFirstRobotFaultCode;
  const bool known_result =
      static_cast<std::uint16_t>(m.command_result) <= static_cast<std::uint16_t>(CommandResult::not_ready);
  // The flags must agree with the codes: a robot side that sets one without the other is wrong.
  const bool consistent = m.fault == (m.fault_code != FaultCode::none) &&
                          m.command_timeout == (m.fault_code == FaultCode::command_timeout) &&
                          m.holding == (m.command_result != CommandResult::applied) && !(m.fault && m.ready);
  return known_fault && known_result && consistent ? DecodeStatus::ok : DecodeStatus::out_of_range;
}

DecodeStatus validate(const RobotCommand& m) {
  const bool moves = m.counts != plant::AlterCounts{};
  if (m.state_sequence == 0 || ((m.hold || m.stop) && moves)) return DecodeStatus::out_of_range;
  return DecodeStatus::ok;
}

DecodeStatus validate(const SensorState& m) {
  if (!finite(m.resolution, m.detection_belt_position)) return DecodeStatus::non_finite;
  if (m.resolution <= 0) return DecodeStatus::out_of_range;
  if (m.detections == 0 && (m.detection_time_ns != 0 || m.detection_belt_position != 0))
    return DecodeStatus::out_of_range;
  return DecodeStatus::ok;
}

DecodeStatus validate(const PartAnalysis& m) {
  if (!finite(m.theta, m.symmetry, m.confidence, m.matching) || !finite(m.position) || !finite(m.processing, m.frames))
    return DecodeStatus::non_finite;
  const auto processing_end = m.processing.begin() + std::min<int>(m.frames, kMaxFrames);
  if (m.frames < 1 || m.frames > kMaxFrames || m.symmetry < 0 || m.confidence < 0 || m.confidence > 1 ||
      m.matching < 0 || std::any_of(m.processing.begin(), processing_end, [](double s) { return s < 0; }) ||
      refusal_code(m.refusal) == kNoRefusalCode)
    return DecodeStatus::out_of_range;
  if (!is_padded_text(m.identity.chars) || !is_text(m.refusal_detail.view())) return DecodeStatus::bad_text;
  return DecodeStatus::ok;
}

DecodeStatus validate(const CellTruth& m) {
  return finite(m.belt_position, m.belt_speed, m.part_theta, m.effector_rotation) && finite(m.part_target) &&
                 finite(m.effector)
             ? DecodeStatus::ok
             : DecodeStatus::non_finite;
}

DecodeStatus validate(const CameraFrame& m) {
  return m.index < kMaxFrames ? DecodeStatus::ok : DecodeStatus::out_of_range;
}

std::size_t encode(const Stamp& s, const Hello& m, std::span<std::byte> out) { return encode_message(s, m, out); }
std::size_t encode(const Stamp& s, const Bye& m, std::span<std::byte> out) { return encode_message(s, m, out); }
std::size_t encode(const Stamp& s, const RobotConfig& m, std::span<std::byte> out) { return encode_message(s, m, out); }
std::size_t encode(const Stamp& s, const RobotState& m, std::span<std::byte> out) { return encode_message(s, m, out); }
std::size_t encode(const Stamp& s, const RobotCommand& m, std::span<std::byte> out) {
  return encode_message(s, m, out);
}
std::size_t encode(const Stamp& s, const SensorState& m, std::span<std::byte> out) { return encode_message(s, m, out); }
std::size_t encode(const Stamp& s, const PartAnalysis& m, std::span<std::byte> out) {
  return encode_message(s, m, out);
}
std::size_t encode(const Stamp& s, const CameraFrame& m, std::span<std::byte> out) { return encode_message(s, m, out); }
std::size_t encode(const Stamp& s, const CellTruth& m, std::span<std::byte> out) { return encode_message(s, m, out); }
std::size_t encode(const Stamp& s, const Message& m, std::span<std::byte> out) {
  return std::visit([&](const auto& message) { return encode_message(s, message, out); }, m);
}

DecodeStatus decode(std::span<const std::byte> packet, Packet& out) {
  if (packet.size() < kHeaderBytes + kChecksumBytes) return DecodeStatus::too_short;
  if (!std::equal(kMagic.begin(), kMagic.end(), packet.begin())) return DecodeStatus::bad_magic;
  Reader header(packet.first(kHeaderBytes).subspan(kMagic.size()));
  Header h;
  header(h.version);
  if (h.version != kProtocolVersion) return DecodeStatus::wrong_version;  // its layout may differ from here on
  std::uint16_t reserved = 0;
  header(h.type), header(h.payload_length), header(reserved);
  header(h.stamp.sequence), header(h.stamp.sender_time_ns), header(h.stamp.echo_sequence);
  if (packet.size() != kHeaderBytes + h.payload_length + kChecksumBytes) return DecodeStatus::length_mismatch;
  const std::size_t checked = kHeaderBytes + h.payload_length;
  std::uint32_t sent_checksum = 0;
  Reader(packet.subspan(checked))(sent_checksum);
  if (sent_checksum != checksum(packet.first(checked))) return DecodeStatus::bad_checksum;
  if (reserved != 0 || h.stamp.sequence == 0) return DecodeStatus::bad_header;

  const auto payload = packet.subspan(kHeaderBytes, h.payload_length);
  DecodeStatus status = DecodeStatus::unknown_type;
  switch (h.type) {
    case MessageType::hello: status = decode_payload<Hello>(payload, out.message); break;
    case MessageType::bye: status = decode_payload<Bye>(payload, out.message); break;
    case MessageType::robot_config: status = decode_payload<RobotConfig>(payload, out.message); break;
    case MessageType::robot_state: status = decode_payload<RobotState>(payload, out.message); break;
    case MessageType::robot_command: status = decode_payload<RobotCommand>(payload, out.message); break;
    case MessageType::sensor_state: status = decode_payload<SensorState>(payload, out.message); break;
    case MessageType::part_analysis: status = decode_payload<PartAnalysis>(payload, out.message); break;
    case MessageType::camera_frame: status = decode_payload<CameraFrame>(payload, out.message); break;
    case MessageType::cell_truth: status = decode_payload<CellTruth>(payload, out.message); break;
  }
  if (status == DecodeStatus::ok) out.header = h;
  return status;
}

}  // namespace workcell::link
