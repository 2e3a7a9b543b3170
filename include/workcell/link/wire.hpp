#pragma once
// The link's wire format (docs/protocol.md): a 28-byte little-endian header, the message's payload
// and a CRC-32 of both. decode() validates everything a packet says before it hands a message out
// and names each rejection with a code; it never throws, never reads outside the packet and never
// allocates. encode() refuses a message decode() would refuse, so a valid sender never sends one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "workcell/link/messages.hpp"

namespace workcell::link {

inline constexpr std::array<std::byte, 4> kMagic{std::byte{'W'}, std::byte{'C'}, std::byte{'L'}, std::byte{'K'}};
inline constexpr std::size_t kHeaderBytes = 28;
inline constexpr std::size_t kChecksumBytes = 4;
inline constexpr std::size_t kMaxPayloadBytes = 1046;  // CameraFrame's
inline constexpr std::size_t kMaxPacketBytes = kHeaderBytes + kMaxPayloadBytes + kChecksumBytes;

// What the sender puts in a header besides the version, the type and the length.
struct Stamp {
  std::uint32_t sequence = 1;        // the sender's packet number, never 0 (it wraps from 2³² − 1 to 1)
  std::uint64_t sender_time_ns = 0;  // sender's CLOCK_MONOTONIC when it sent the packet
  std::uint32_t echo_sequence = 0;   // the newest packet the sender accepted from the receiver, 0: none yet
};

struct Header {
  std::uint16_t version = kProtocolVersion;
  MessageType type = MessageType::hello;
  std::uint16_t payload_length = 0;  // bytes
  Stamp stamp;
};

struct Packet {
  Header header;
  Message message;
};

enum class DecodeStatus : std::uint8_t {
  ok,
  too_short,           // shorter than a header and a checksum
  bad_magic,           // not this protocol
  wrong_version,       // this protocol, another version: nothing after the version is read
  length_mismatch,     // the packet's size is not the header's payload length: truncated or over-long
  bad_checksum,        // corrupted
  bad_header,          // reserved field not zero, or sequence 0
  unknown_type,        //
  bad_payload_length,  // not the length the type's fields take
  non_finite,          // a floating-point field is NaN or infinite
  out_of_range,        // a field outside its range: unknown flag bits or codes, frames, confidence…
  bad_text,            // a text field is not NUL-padded UTF-8 without control characters
};
std::string_view to_string(DecodeStatus status);

// Whether decode() would accept the message's fields: ok, non_finite, out_of_range or bad_text.
DecodeStatus validate(const Hello& message);
DecodeStatus validate(const Bye& message);
DecodeStatus validate(const RobotConfig& message);
DecodeStatus validate(const RobotState& message);
DecodeStatus validate(const RobotCommand& message);
DecodeStatus validate(const SensorState& message);
DecodeStatus validate(const PartAnalysis& message);
DecodeStatus validate(const CameraFrame& message);
DecodeStatus validate(const CellTruth& message);

// The packet's bytes written to the front of `out`: their number, or 0 when `out` is too small,
// the stamp's sequence is 0, or validate(message) is not ok.
std::size_t encode(const Stamp& stamp, const Hello& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const Bye& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const RobotConfig& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const RobotState& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const RobotCommand& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const SensorState& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const PartAnalysis& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const CameraFrame& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const CellTruth& message, std::span<std::byte> out);
std::size_t encode(const Stamp& stamp, const Message& message, std::span<std::byte> out);

// One received datagram, whole. `out` holds the packet only when the result is ok.
DecodeStatus decode(std::span<const std::byte> packet, Packet& out);

// The CRC-32 of the protocol (zlib's: ISO-HDLC, reflected 0x04C11DB7, initial and final XOR ~0).
std::uint32_t checksum(std::span<const std::byte> bytes);

}  // namespace workcell::link
