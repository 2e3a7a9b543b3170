#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <system_error>
#include <variant>
#include <vector>

#include "support.hpp"
#include "workcell/link/session.hpp"
#include "workcell/link/udp.hpp"

using namespace workcell;
using namespace workcell::link;
using namespace std::chrono_literals;

namespace {

// Long enough never to expire on a loaded machine: the tests assert what arrives, never how fast.
constexpr auto kPatience = 10s;

// Endpoints on ephemeral ports and a session each way between them.
struct Pair {
  UdpEndpoint robot_endpoint{LoopbackAddress{}};
  UdpEndpoint controller_endpoint{LoopbackAddress{}};
  Session robot{robot_endpoint, controller_endpoint.local()};
  Session controller{controller_endpoint, robot_endpoint.local()};
};

}  // namespace

TEST(LoopbackAddress, ParsesOnly127001) {
  EXPECT_EQ(LoopbackAddress::parse("127.0.0.1:30001").port, 30001);
  EXPECT_EQ(LoopbackAddress::parse("127.0.0.1:0").port, 0);
  EXPECT_EQ(to_string(LoopbackAddress{6510}), "127.0.0.1:6510");
  // Parsing only: these addresses are refused before any socket exists, nothing is sent to them.
  for (const char* other : {"10.0.0.2:30001", "192.168.1.20:6510", "0.0.0.0:30001", "127.0.0.2:30001",
                            "localhost:30001", "[::1]:30001", "::1:30001", " 127.0.0.1:30001"}) {
    try {
      LoopbackAddress::parse(other);
      ADD_FAILURE() << other << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "link address '" + std::string(other) +
                                           "' refused: the link runs on 127.0.0.1 only, never on another address");
    }
  }
  for (const char* bad : {"127.0.0.1", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:-1", "127.0.0.1:80x"})
    EXPECT_THROW(LoopbackAddress::parse(bad), std::invalid_argument) << bad;
}

TEST(UdpEndpoint, BindsAnEphemeralPortAndRefusesATakenOne) {
  UdpEndpoint a{LoopbackAddress{}};
  UdpEndpoint b{LoopbackAddress{}};
  EXPECT_NE(a.local().port, 0);
  EXPECT_NE(a.local().port, b.local().port);
  EXPECT_THROW(UdpEndpoint{a.local()}, std::system_error);
  EXPECT_EQ(a.receive(0ns).status, Datagram::Status::timed_out);
}

TEST(UdpEndpoint, DeliversDatagramsWholeAndTellsOverlongOnes) {
  UdpEndpoint a{LoopbackAddress{}};
  UdpEndpoint b{LoopbackAddress{}};
  const auto packet = link::test::encoded(link::test::sample_frame());
  ASSERT_EQ(a.send_to(b.local(), packet), SendStatus::sent);
  Datagram d = b.receive(kPatience);
  ASSERT_EQ(d.status, Datagram::Status::received);
  EXPECT_EQ(d.from, a.local());
  EXPECT_TRUE(std::equal(d.bytes.begin(), d.bytes.end(), packet.begin(), packet.end()));

  const std::vector<std::byte> overlong(kMaxPacketBytes + 1, std::byte{0x5A});
  ASSERT_EQ(a.send_to(b.local(), overlong), SendStatus::sent);
  d = b.receive(kPatience);
  EXPECT_EQ(d.status, Datagram::Status::truncated);
  EXPECT_EQ(d.bytes.size(), kMaxPacketBytes);
}

TEST(Session, ExchangesAThousandStatesAndCommands) {
  Pair link;
  Packet packet;
  ASSERT_EQ(link.robot.send(Hello{Role::robot}), SendStatus::sent);
  ASSERT_EQ(link.controller.receive(packet, kPatience), ReceiveStatus::accepted);
  EXPECT_EQ(std::get<Hello>(packet.message).role, Role::robot);
  ASSERT_EQ(link.robot.send(link::test::sample_config()), SendStatus::sent);
  ASSERT_EQ(link.controller.receive(packet, kPatience), ReceiveStatus::accepted);
  EXPECT_EQ(std::get<RobotConfig>(packet.message), link::test::sample_config());
  ASSERT_EQ(link.controller.send(Hello{Role::controller}), SendStatus::sent);
  ASSERT_EQ(link.robot.receive(packet, kPatience), ReceiveStatus::accepted);

  constexpr int kPairs = 1000;
  std::uint32_t applied = 0;
  for (int k = 0; k < kPairs; ++k) {
    RobotState state = link::test::sample_state();
    state.cycle = static_cast<std::uint64_t>(k);
    state.joint_registers[0] = static_cast<std::uint16_t>(3 * k);
    state.applied_command_sequence = applied;
    ASSERT_EQ(link.robot.send(state), SendStatus::sent);
    const std::uint32_t state_sequence = link.robot.last_sent();

    ASSERT_EQ(link.controller.receive(packet, kPatience), ReceiveStatus::accepted);
    ASSERT_EQ(packet.header.type, MessageType::robot_state);
    EXPECT_EQ(std::get<RobotState>(packet.message), state);
    EXPECT_EQ(packet.header.stamp.echo_sequence, k == 0 ? 1u : applied);  // the robot echoes our last packet
    RobotCommand command{.state_sequence = packet.header.stamp.sequence, .counts = {{k, -k, 2 * k}, 3 * k}};
    ASSERT_EQ(link.controller.send(command), SendStatus::sent);

    ASSERT_EQ(link.robot.receive(packet, kPatience), ReceiveStatus::accepted);
    const auto& received = std::get<RobotCommand>(packet.message);
    EXPECT_EQ(received.state_sequence, state_sequence);
    EXPECT_EQ(received.counts, (plant::AlterCounts{{k, -k, 2 * k}, 3 * k}));
    EXPECT_EQ(packet.header.stamp.echo_sequence, state_sequence);
    applied = packet.header.stamp.sequence;
  }
  EXPECT_EQ(link.controller.counters(), (LinkCounters{.received = kPairs + 2, .accepted = kPairs + 2}));
  EXPECT_EQ(link.robot.counters(), (LinkCounters{.received = kPairs + 1, .accepted = kPairs + 1}));
  EXPECT_EQ(link.controller.receive(packet, 0ns), ReceiveStatus::timed_out);
}

TEST(Session, DropsPacketsFromAnyoneButThePeer) {
  Pair link;
  UdpEndpoint stranger{LoopbackAddress{}};
  const auto packet = link::test::encoded(Hello{Role::robot});
  ASSERT_EQ(stranger.send_to(link.controller_endpoint.local(), packet), SendStatus::sent);
  Packet out;
  EXPECT_EQ(link.controller.receive(out, kPatience), ReceiveStatus::rejected);
  EXPECT_EQ(link.controller.counters(), (LinkCounters{.received = 1, .foreign = 1}));
}

TEST(Session, CountsAnOverlongDatagramAsMalformed) {
  Pair link;
  const std::vector<std::byte> overlong(2000, std::byte{0});
  ASSERT_EQ(link.robot_endpoint.send_to(link.controller_endpoint.local(), overlong), SendStatus::sent);
  Packet out;
  EXPECT_EQ(link.controller.receive(out, kPatience), ReceiveStatus::rejected);
  EXPECT_EQ(link.controller.counters(), (LinkCounters{.received = 1, .malformed = 1}));
}

TEST(Session, AHelloRestartsThePeersStream) {
  Pair link;
  Packet out;
  for (std::uint32_t s : {500u, 501u}) {
    ASSERT_EQ(link.robot_endpoint.send_to(link.controller_endpoint.local(),
                                          link::test::encoded(link::test::sample_state(), {.sequence = s})),
              SendStatus::sent);
    ASSERT_EQ(link.controller.receive(out, kPatience), ReceiveStatus::accepted);
  }
  // The robot restarts and numbers from 1 again: only its Hello lets the controller follow.
  const auto restarted_state = link::test::encoded(link::test::sample_state(), {.sequence = 2});
  ASSERT_EQ(link.robot_endpoint.send_to(link.controller_endpoint.local(), restarted_state), SendStatus::sent);
  EXPECT_EQ(link.controller.receive(out, kPatience), ReceiveStatus::rejected);
  const auto hello = link::test::encoded(Hello{Role::robot}, {.sequence = 1});
  ASSERT_EQ(link.robot_endpoint.send_to(link.controller_endpoint.local(), hello), SendStatus::sent);
  EXPECT_EQ(link.controller.receive(out, kPatience), ReceiveStatus::accepted);
  ASSERT_EQ(link.robot_endpoint.send_to(link.controller_endpoint.local(), restarted_state), SendStatus::sent);
  EXPECT_EQ(link.controller.receive(out, kPatience), ReceiveStatus::accepted);
  EXPECT_EQ(link.controller.counters(), (LinkCounters{.received = 5, .accepted = 4, .late = 1}));
}

// 10 000 bad packets of every kind over loopback, with valid states among them: the receiver drops
// and counts each bad one, and accepts every valid one, in order.
TEST(Session, SurvivesABurstOfBadPacketsAndKeepsTheValidOnesInOrder) {
  Pair link;
  constexpr int kBad = 10'000;
  constexpr int kBatch = 32;  // sent before the receiver drains them: well within its socket buffer
  const LoopbackAddress to = link.controller_endpoint.local();
  UdpEndpoint& from = link.robot_endpoint;

  auto state_packet = [](std::uint32_t sequence) {
    RobotState state = link::test::sample_state();
    state.cycle = sequence;
    return link::test::encoded(state, {.sequence = sequence});
  };
  LinkCounters expected;
  std::vector<std::uint64_t> expected_cycles;
  std::uint32_t next = 1000;  // valid states go 1000, 1002, 1004…: the odd ones are held back to come late
  std::vector<std::byte> last_valid;
  bool held_back_sent = false;  // the state skipped before the last valid one

  std::uint64_t sent = 0;
  std::vector<std::uint64_t> accepted_cycles;
  Packet packet;
  auto drain = [&] {
    while (link.controller.counters().received < sent) {
      const ReceiveStatus status = link.controller.receive(packet, kPatience);
      ASSERT_NE(status, ReceiveStatus::timed_out) << "lost datagrams on loopback";
      ASSERT_NE(status, ReceiveStatus::failed);
      if (status == ReceiveStatus::accepted) accepted_cycles.push_back(std::get<RobotState>(packet.message).cycle);
    }
  };
  auto send = [&](const std::vector<std::byte>& bytes) {
    ASSERT_EQ(from.send_to(to, bytes), SendStatus::sent);
    if (++sent % kBatch == 0) drain();
  };

  for (int i = 0; i < kBad; ++i) {
    if (i % 10 == 0) {
      last_valid = state_packet(next);
      send(last_valid);
      ++expected.received, ++expected.accepted;
      expected_cycles.push_back(next);
      next += 2;
      held_back_sent = false;
    }
    std::vector<std::byte> bad = last_valid;
    switch (i % 8) {
      case 0:  // garbage of every length
        bad.assign(static_cast<std::size_t>(i % 97), static_cast<std::byte>(i));
        ++expected.malformed;
        break;
      case 1:  // a flipped payload bit
        bad[kHeaderBytes + static_cast<std::size_t>(i) % 38] ^= std::byte{0x10};
        ++expected.bad_checksum;
        break;
      case 2:  // another version
        bad[4] = std::byte{kProtocolVersion + 1};
        ++expected.wrong_version;
        break;
      case 3:  // replayed
        ++expected.duplicate;
        break;
      case 4:  // the sequence skipped before the last valid one, arriving after it: overtaken, then a copy
        bad = state_packet(next - 3);
        ++(held_back_sent ? expected.duplicate : expected.out_of_order);
        held_back_sent = true;
        break;
      case 5:  // very old
        bad = state_packet(next - 1 - 2 * SequenceFilter::kWindow);
        ++expected.late;
        break;
      case 6:  // cut short
        bad.resize(bad.size() - 1 - static_cast<std::size_t>(i) % 20);
        ++expected.malformed;
        break;
      case 7:                                      // consistent framing, a field out of range
        bad[kHeaderBytes + 16] = std::byte{0xF0};  // unknown status bits
        link::test::reseal(bad);
        ++expected.malformed;
        break;
    }
    send(bad);
    ++expected.received;
    if (HasFatalFailure()) return;
  }
  drain();

  EXPECT_EQ(link.controller.counters(), expected);
  EXPECT_EQ(expected.rejected(), static_cast<std::uint64_t>(kBad));
  EXPECT_EQ(accepted_cycles, expected_cycles);
}
