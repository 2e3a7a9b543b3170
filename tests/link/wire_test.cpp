#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "support.hpp"
#include "workcell/control/observation.hpp"
#include "workcell/link/sequence.hpp"
#include "workcell/link/wire.hpp"

using namespace workcell;
using namespace workcell::link;
using link::test::Bytes;
using link::test::encoded;
using link::test::seal;

namespace {

DecodeStatus decode_bytes(const std::vector<std::byte>& bytes) {
  Packet packet;
  return decode(bytes, packet);
}

void put(std::vector<std::byte>& packet, std::size_t offset, std::uint64_t value, int n) {
  for (int i = 0; i < n; ++i) packet[offset + static_cast<std::size_t>(i)] = static_cast<std::byte>(value >> (8 * i));
}

// A RobotState payload with the given status flags and codes, the rest as in sample_state().
std::vector<std::byte> state_payload(std::uint16_t status, std::uint16_t fault, std::uint16_t result) {
  Bytes b;
  b.u64(9).u64(1000).u16(status).u16(fault).u16(result);
  for (int j = 0; j < kJoints; ++j) b.u16(100 * j);
  b.u32(41);
  return b.data;
}

// A PartAnalysis payload, byte by byte, with `frames` processing times and the given texts.
std::vector<std::byte> part_payload(std::uint16_t frames, std::string_view identity, std::string_view detail,
                                    double confidence = 0.5, std::uint16_t refusal = 4) {
  Bytes b;
  b.u32(1).u16(1).f64(0.1).f64(0.2).f64(0.3).u64(77).f64(0.4).f64(0.0).text(identity, 32).f64(confidence);
  b.u16(refusal).f64(0.01).u16(frames);
  for (int i = 0; i < frames; ++i) b.f64(0.002);
  b.u8(detail.size()).text(detail, detail.size());
  return b.data;
}

}  // namespace

TEST(Checksum, IsTheStandardCrc32) {
  const std::string check = "123456789";
  std::vector<std::byte> bytes(check.size());
  std::memcpy(bytes.data(), check.data(), check.size());
  EXPECT_EQ(checksum(bytes), 0xCBF43926u);  // the CRC-32's published check value
  EXPECT_EQ(checksum(bytes), link::test::reference_crc32(bytes, bytes.size()));
}

TEST(Wire, EveryMessageRoundTrips) {
  const Stamp stamp{0xFFFF'FFFF, 0xFEDC'BA98'7654'3210, 0x8000'0001};
  for (const Message& message : link::test::every_message()) {
    const auto bytes = encoded(message, stamp);
    ASSERT_FALSE(bytes.empty());
    Packet packet;
    ASSERT_EQ(decode(bytes, packet), DecodeStatus::ok) << "type index " << message.index();
    EXPECT_EQ(packet.message, message);
    EXPECT_EQ(packet.header.version, kProtocolVersion);
    EXPECT_EQ(packet.header.payload_length, bytes.size() - kHeaderBytes - kChecksumBytes);
    EXPECT_EQ(packet.header.stamp.sequence, stamp.sequence);
    EXPECT_EQ(packet.header.stamp.sender_time_ns, stamp.sender_time_ns);
    EXPECT_EQ(packet.header.stamp.echo_sequence, stamp.echo_sequence);
    EXPECT_EQ(static_cast<std::size_t>(packet.message.index()), message.index());
  }
}

TEST(Wire, PacketsAreLaidOutAsTheProtocolDocumentSays) {
  // docs/protocol.md's example: a RobotCommand answering state 42.
  Bytes payload;
  payload.u32(42).u16(0b100).u32(100).u32(static_cast<std::uint32_t>(-200)).u32(0x7FFF'FFFF);
  payload.u32(static_cast<std::uint32_t>(-1500));  // the rotation's counts
  EXPECT_EQ(encoded(link::test::sample_command()), seal(18, payload.data));

  Bytes state = Bytes{}.u64(0x1'0000'0002).u64(987654321012).u16(0b0001).u16(0).u16(0);
  for (std::uint64_t r : {0, 1, 0x7FFF, 0x8000, 0xFFFE, 0xFFFF}) state.u16(r);
  state.u32(0xFFFF'FFF0);
  EXPECT_EQ(encoded(link::test::sample_state()), seal(17, state.data));

  const auto c = link::test::sample_config();
  Bytes config = Bytes{}.f64(c.quantum).f64(c.sample_period).f64(c.max_increment);
  config.f64(c.rotation_quantum).f64(c.max_rotation_increment);
  for (double a : c.preset_angles) config.f64(a);
  config.u16(3);
  EXPECT_EQ(encoded(c), seal(16, config.data));

  const auto s = link::test::sample_sensor();
  Bytes sensor = Bytes{}.u64(s.sample_time_ns).u64(static_cast<std::uint64_t>(s.belt_counts)).f64(s.resolution);
  sensor.u32(3).u64(s.detection_time_ns).f64(1.25);
  EXPECT_EQ(encoded(s), seal(32, sensor.data));

  PartAnalysis part;
  part.detection = 1, part.found = true, part.position = {0.1, 0.2, 0.3}, part.belt_counts = 77, part.theta = 0.4;
  part.identity = plant::PartName::of("disc"), part.confidence = 0.5, part.matching = 0.01, part.frames = 2;
  part.processing[0] = part.processing[1] = 0.002;
  part.refusal_detail = RefusalDetail::of("why");
  EXPECT_EQ(encoded(part), seal(33, part_payload(2, "disc", "why")));

  EXPECT_EQ(encoded(Hello{Role::controller}), seal(1, Bytes{}.u16(3).data));
  EXPECT_EQ(encoded(Bye{Bye::Reason::fault}), seal(2, Bytes{}.u16(1).data));
}

TEST(Wire, PayloadLengthsAreThoseOfTheMessageTable) {
  auto payload = [](const Message& m) { return encoded(m).size() - kHeaderBytes - kChecksumBytes; };
  EXPECT_EQ(payload(Hello{}), 2u);
  EXPECT_EQ(payload(Bye{}), 2u);
  EXPECT_EQ(payload(link::test::sample_config()), 90u);
  EXPECT_EQ(payload(link::test::sample_state()), 38u);
  EXPECT_EQ(payload(link::test::sample_command()), 22u);
  EXPECT_EQ(payload(link::test::sample_sensor()), 44u);
  const auto part = link::test::sample_part(5);
  EXPECT_EQ(payload(part), 106u + 8 * 5 + 1 + part.refusal_detail.length);
  EXPECT_EQ(payload(link::test::sample_frame()), kMaxPayloadBytes);
  EXPECT_EQ(encoded(link::test::sample_frame()).size(), kMaxPacketBytes);

  PartAnalysis largest = link::test::sample_part(kMaxFrames);
  largest.refusal_detail = RefusalDetail::of(std::string(400, 'x'));
  EXPECT_EQ(largest.refusal_detail.length, kMaxRefusalDetailBytes);
  EXPECT_EQ(payload(largest), 106u + 8 * kMaxFrames + 1 + kMaxRefusalDetailBytes);
  EXPECT_LE(encoded(largest).size(), kMaxPacketBytes);
}

TEST(Wire, CellTruthRoundTripsAndRefusesNonFiniteValues) {
  const CellTruth truth{123, 0.5, 0.1, {-0.3, 0.5, -0.2}, {-0.31, 0.49, -0.19}, 0.35, 0.349};
  std::array<std::byte, kMaxPacketBytes> buffer{};
  const auto n = encode(Stamp{}, truth, buffer);
  EXPECT_EQ(n, kHeaderBytes + 88 + kChecksumBytes);
  Packet packet;
  ASSERT_EQ(decode(std::span<const std::byte>(buffer).first(n), packet), DecodeStatus::ok);
  EXPECT_EQ(std::get<CellTruth>(packet.message), truth);
  auto bad = truth;
  bad.effector[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate(bad), DecodeStatus::non_finite);
  EXPECT_EQ(encode(Stamp{}, bad, buffer), 0u);
  bad = truth;
  bad.effector_rotation = std::numeric_limits<double>::infinity();
  EXPECT_EQ(validate(bad), DecodeStatus::non_finite);
}

TEST(Wire, FramesLimitIsTheControllersObservationLimit) { EXPECT_EQ(kMaxFrames, control::Observation::kMaxFrames); }

TEST(Wire, EverySingleByteCorruptionIsRejected) {
  for (const Message& message : link::test::every_message()) {
    const auto good = encoded(message);
    auto bytes = good;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      for (unsigned flip = 1; flip < 256; ++flip) {
        bytes[i] = good[i] ^ static_cast<std::byte>(flip);
        ASSERT_NE(decode_bytes(bytes), DecodeStatus::ok) << "type index " << message.index() << ", byte " << i;
      }
      bytes[i] = good[i];
    }
  }
}

TEST(Wire, TruncatedAndOverlongPacketsAreRejected) {
  for (const Message& message : link::test::every_message()) {
    const auto good = encoded(message);
    for (std::size_t n = 0; n < good.size(); ++n) {
      const std::vector<std::byte> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
      const DecodeStatus status = decode_bytes(cut);
      EXPECT_EQ(status, n < kHeaderBytes + kChecksumBytes ? DecodeStatus::too_short : DecodeStatus::length_mismatch);
    }
    for (std::size_t extra : {1u, 4u, 100u}) {
      auto longer = good;
      longer.resize(good.size() + extra, std::byte{0});
      EXPECT_EQ(decode_bytes(longer), DecodeStatus::length_mismatch);
    }
  }
  // Consistent header and checksum, but not the length the type's fields take.
  auto state = state_payload(1, 0, 0);
  auto shorter = state, longer = state;
  shorter.pop_back();
  longer.push_back(std::byte{0});
  EXPECT_EQ(decode_bytes(seal(17, state)), DecodeStatus::ok);
  EXPECT_EQ(decode_bytes(seal(17, shorter)), DecodeStatus::bad_payload_length);
  EXPECT_EQ(decode_bytes(seal(17, longer)), DecodeStatus::bad_payload_length);
  EXPECT_EQ(decode_bytes(seal(1, {})), DecodeStatus::bad_payload_length);
  auto part = part_payload(2, "disc", "");
  part.push_back(std::byte{0});
  EXPECT_EQ(decode_bytes(seal(33, part)), DecodeStatus::bad_payload_length);
}

TEST(Wire, AnotherVersionIsTheWrongVersionWhateverFollows) {
  for (const std::uint16_t version : std::initializer_list<std::uint16_t>{0, 1, 3, 0x0100, 0xFFFF}) {
    auto bytes = encoded(link::test::sample_state());
    put(bytes, 4, version, 2);
    EXPECT_EQ(decode_bytes(bytes), DecodeStatus::wrong_version);
    bytes.resize(40);  // a future version's packet: another layout, another checksum
    EXPECT_EQ(decode_bytes(bytes), DecodeStatus::wrong_version);
  }
  LinkCounters counters;
  counters.count(DecodeStatus::wrong_version);
  EXPECT_EQ(counters.wrong_version, 1u);
  EXPECT_EQ(counters.received, 1u);
  EXPECT_EQ(counters.malformed, 0u);
}

TEST(Wire, HeaderFieldsAreChecked) {
  auto bytes = encoded(link::test::sample_command());
  put(bytes, 0, 'X', 1);
  EXPECT_EQ(decode_bytes(bytes), DecodeStatus::bad_magic);
  const auto hold = Bytes{}.u32(1).u16(0).u32(0).u32(0).u32(0).u32(0).data;
  EXPECT_EQ(decode_bytes(seal(18, hold, 0)), DecodeStatus::bad_header);
  EXPECT_EQ(decode_bytes(seal(18, hold, 1, kProtocolVersion, 1)), DecodeStatus::bad_header);
  EXPECT_EQ(decode_bytes(seal(18, hold, 1)), DecodeStatus::ok);
  for (const std::uint16_t type : std::initializer_list<std::uint16_t>{0, 3, 15, 19, 35, 0xFFFF})
    EXPECT_EQ(decode_bytes(seal(type, Bytes{}.u16(1).data)), DecodeStatus::unknown_type) << type;
}

TEST(Wire, NonFiniteValuesAreRejected) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::signaling_NaN()};
  // Offsets in the payload of every floating-point field (docs/protocol.md).
  const struct {
    Message message;
    std::vector<std::size_t> offsets;
  } cases[] = {
      {link::test::sample_config(), {0, 8, 16, 24, 32, 40, 48, 56, 64, 72, 80}},
      {link::test::sample_sensor(), {16, 36}},
      {link::test::sample_part(3), {6, 14, 22, 38, 46, 86, 96, 106, 114, 122}},
  };
  for (const auto& c : cases) {
    for (std::size_t offset : c.offsets) {
      for (double value : bad) {
        auto bytes = encoded(c.message);
        put(bytes, kHeaderBytes + offset, std::bit_cast<std::uint64_t>(value), 8);
        link::test::reseal(bytes);
        EXPECT_EQ(decode_bytes(bytes), DecodeStatus::non_finite) << "offset " << offset;
      }
    }
  }
  auto config = link::test::sample_config();
  config.preset_angles[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate(config), DecodeStatus::non_finite);
  std::vector<std::byte> out(kMaxPacketBytes);
  EXPECT_EQ(encode({}, config, out), 0u);  // never sent
}

TEST(Wire, DefaultStateHelloAndPartAnalysisAreValid) {
  EXPECT_EQ(validate(RobotState{}), DecodeStatus::ok);
  EXPECT_EQ(validate(PartAnalysis{}), DecodeStatus::ok);
  EXPECT_EQ(validate(Hello{}), DecodeStatus::ok);
}

TEST(Wire, FieldsOutOfRangeAreRejected) {
  const auto status = [](std::uint16_t type, const std::vector<std::byte>& payload) {
    return decode_bytes(seal(type, payload));
  };
  // Status flags and codes: unknown bits or codes, and flags that disagree with the codes.
  EXPECT_EQ(status(17, state_payload(0b0001, 0, 0)), DecodeStatus::ok);
  EXPECT_EQ(status(17, state_payload(0b1110, 1, 4)), DecodeStatus::ok);       // command timeout
  EXPECT_EQ(status(17, state_payload(0b0110, 0x8001, 4)), DecodeStatus::ok);  // the robot's own fault code
  EXPECT_EQ(status(17, state_payload(0b10001, 0, 0)), DecodeStatus::out_of_range);
  EXPECT_EQ(status(17, state_payload(0b0110, 7, 4)), DecodeStatus::out_of_range);
  EXPECT_EQ(status(17, state_payload(0b0001, 0, 5)), DecodeStatus::out_of_range);
  EXPECT_EQ(status(17, state_payload(0b0100, 0, 4)), DecodeStatus::out_of_range);  // fault without a code
  EXPECT_EQ(status(17, state_payload(0b0110, 1, 4)), DecodeStatus::out_of_range);  // timeout code, no flag
  EXPECT_EQ(status(17, state_payload(0b0001, 0, 1)), DecodeStatus::out_of_range);  // missed, not holding
  EXPECT_EQ(status(17, state_payload(0b0111, 4, 4)), DecodeStatus::out_of_range);  // ready while faulted

  auto command = [](std::uint32_t state, std::uint16_t flags, std::int32_t x, std::int32_t rotation = 0) {
    return Bytes{}
        .u32(state)
        .u16(flags)
        .u32(static_cast<std::uint32_t>(x))
        .u32(0)
        .u32(0)
        .u32(static_cast<std::uint32_t>(rotation))
        .data;
  };
  EXPECT_EQ(status(18, command(5, 0b001, 0)), DecodeStatus::ok);
  EXPECT_EQ(status(18, command(5, 0, 10, -7)), DecodeStatus::ok);
  EXPECT_EQ(status(18, command(5, 0b001, 1)), DecodeStatus::out_of_range);      // hold with counts
  EXPECT_EQ(status(18, command(5, 0b001, 0, 1)), DecodeStatus::out_of_range);   // hold with a rotation
  EXPECT_EQ(status(18, command(5, 0b010, 0, -1)), DecodeStatus::out_of_range);  // stop with a rotation
  EXPECT_EQ(status(18, command(5, 0b010, -1)), DecodeStatus::out_of_range);     // stop with counts
  EXPECT_EQ(status(18, command(5, 0b1000, 0)), DecodeStatus::out_of_range);
  EXPECT_EQ(status(18, command(0, 0, 0)), DecodeStatus::out_of_range);  // answers no state

  for (const std::uint16_t role : std::initializer_list<std::uint16_t>{0, 4})
    EXPECT_EQ(status(1, Bytes{}.u16(role).data), DecodeStatus::out_of_range);
  EXPECT_EQ(status(2, Bytes{}.u16(3).data), DecodeStatus::out_of_range);

  // Frames: 1 to kMaxFrames, with as many processing times.
  EXPECT_EQ(status(33, part_payload(1, "disc", "")), DecodeStatus::ok);
  EXPECT_EQ(status(33, part_payload(kMaxFrames, "disc", "")), DecodeStatus::ok);
  EXPECT_EQ(status(33, part_payload(0, "disc", "")), DecodeStatus::out_of_range);
  EXPECT_EQ(status(33, part_payload(kMaxFrames + 1, "disc", "")), DecodeStatus::out_of_range);
  EXPECT_EQ(status(33, part_payload(1000, "disc", "")), DecodeStatus::out_of_range);
  EXPECT_EQ(status(33, part_payload(2, "disc", "", 1.0 + 1e-12)), DecodeStatus::out_of_range);
  EXPECT_EQ(status(33, part_payload(2, "disc", "", -0.1)), DecodeStatus::out_of_range);
  EXPECT_EQ(status(33, part_payload(2, "disc", "", 0.5, 5)), DecodeStatus::out_of_range);

  auto config = link::test::sample_config();
  config.command_timeout_periods = 0;
  EXPECT_EQ(validate(config), DecodeStatus::out_of_range);
  config = link::test::sample_config();
  config.quantum = 0;
  EXPECT_EQ(validate(config), DecodeStatus::out_of_range);
  config = link::test::sample_config();
  config.rotation_quantum = 0;
  EXPECT_EQ(validate(config), DecodeStatus::out_of_range);
  config = link::test::sample_config();
  config.max_rotation_increment = -0.01;
  EXPECT_EQ(validate(config), DecodeStatus::out_of_range);
  auto sensor = link::test::sample_sensor();
  sensor.resolution = -1e-5;
  EXPECT_EQ(validate(sensor), DecodeStatus::out_of_range);
  sensor = link::test::sample_sensor();
  sensor.detections = 0;  // an event without a count
  EXPECT_EQ(validate(sensor), DecodeStatus::out_of_range);
  auto frame = link::test::sample_frame();
  frame.index = kMaxFrames;
  EXPECT_EQ(validate(frame), DecodeStatus::out_of_range);
}

TEST(Wire, TextMustBePaddedUtf8WithoutControlCharacters) {
  const auto status = [](std::string_view identity, std::string_view detail) {
    return decode_bytes(seal(33, part_payload(1, identity, detail)));
  };
  EXPECT_EQ(status("", ""), DecodeStatus::ok);
  EXPECT_EQ(status("bracket-L", "area 1234 mm² exceeds…"), DecodeStatus::ok);
  EXPECT_EQ(status(std::string(31, 'a'), std::string(255, 'b')), DecodeStatus::ok);
  EXPECT_EQ(status(std::string(32, 'a'), ""), DecodeStatus::bad_text);     // no NUL
  EXPECT_EQ(status(std::string("ab\0c", 4), ""), DecodeStatus::bad_text);  // not zero after the NUL
  EXPECT_EQ(status("a\tb", ""), DecodeStatus::bad_text);
  EXPECT_EQ(status("", "two\nlines"), DecodeStatus::bad_text);
  EXPECT_EQ(status("", std::string("nul\0", 4)), DecodeStatus::bad_text);
  EXPECT_EQ(status("", "\x7f"), DecodeStatus::bad_text);
  EXPECT_EQ(status("", "\xc2\x85"), DecodeStatus::bad_text);          // C1 control (NEL)
  EXPECT_EQ(status("", "\xc0\xaf"), DecodeStatus::bad_text);          // overlong '/'
  EXPECT_EQ(status("", "\xed\xa0\x80"), DecodeStatus::bad_text);      // a surrogate
  EXPECT_EQ(status("", "\xf4\x90\x80\x80"), DecodeStatus::bad_text);  // past U+10FFFF
  EXPECT_EQ(status("", "cut \xe2\x80"), DecodeStatus::bad_text);      // a character cut short
  EXPECT_EQ(status("\xff", ""), DecodeStatus::bad_text);
}

TEST(Wire, EncodeRefusesWhatItCannotWrite) {
  const auto part = link::test::sample_part();
  const std::size_t size = encoded(part).size();
  std::vector<std::byte> out(size);
  EXPECT_EQ(encode({}, part, out), size);
  for (std::size_t n = 0; n < size; ++n) EXPECT_EQ(encode({}, part, std::span(out).first(n)), 0u) << n;
  EXPECT_EQ(encode({.sequence = 0}, part, out), 0u);
  auto bad = part;
  bad.frames = 0;
  EXPECT_EQ(encode({}, bad, out), 0u);
}

TEST(RefusalDetail, KeepsWholeCharactersAndNoControls) {
  std::string squares;
  for (int i = 0; i < 200; ++i) squares += "²";  // two bytes each
  const auto cut = RefusalDetail::of(squares);
  EXPECT_EQ(cut.length, 254);
  EXPECT_EQ(cut.view(), squares.substr(0, 254));
  EXPECT_EQ(RefusalDetail::of("a\nb\tc\xff").view(), "a b c?");
  EXPECT_EQ(RefusalDetail::of(std::string(300, 'x')).view(), std::string(255, 'x'));
}

TEST(PartAnalysisMessage, CarriesTheFrameAnalysis) {
  plant::FrameAnalysis analysis;
  analysis.found = false;
  analysis.position = Vec3(0.25, -0.5, 0.02);
  analysis.belt_counts = -7;
  analysis.theta = 1.0;
  analysis.symmetry = 0.5;
  analysis.identity = plant::PartName::of("unknown");
  analysis.confidence = 0.25;
  analysis.refusal = vision::RefusalReason::incomplete;
  analysis.frames = 4;
  analysis.processing = {0.001, 0.002, 0.003, 0.004};
  analysis.matching = 0.02;
  const auto message = part_analysis(analysis, "incomplete: the silhouette still reaches the last row", 9);
  EXPECT_EQ(message.detection, 9u);
  EXPECT_EQ(message.refusal_detail.view(), "incomplete: the silhouette still reaches the last row");

  Packet packet;
  ASSERT_EQ(decode(encoded(message), packet), DecodeStatus::ok);
  const auto back = frame_analysis(std::get<PartAnalysis>(packet.message));
  EXPECT_EQ(back.found, analysis.found);
  EXPECT_EQ(back.position, analysis.position);
  EXPECT_EQ(back.belt_counts, analysis.belt_counts);
  EXPECT_EQ(back.theta, analysis.theta);
  EXPECT_EQ(back.symmetry, analysis.symmetry);
  EXPECT_EQ(back.identity.view(), "unknown");
  EXPECT_EQ(back.confidence, analysis.confidence);
  EXPECT_EQ(back.refusal, analysis.refusal);
  EXPECT_EQ(back.frames, analysis.frames);
  EXPECT_EQ(back.processing, analysis.processing);
  EXPECT_EQ(back.matching, analysis.matching);
}
