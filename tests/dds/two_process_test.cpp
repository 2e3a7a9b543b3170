// The peer runs in a process of its own (tests/dds/dds_peer, peer_process.hpp): what the tests check is
// what crosses between processes over the loopback interface.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "peer_process.hpp"
#include "workcell/dds/channel_transport.hpp"

using namespace workcell;
using namespace std::chrono_literals;
using control::Stamped;
using dds::test::eventually;

namespace {

using Feedback = dds::ChannelTransport<control::FeedbackSample>;

dds::test::PeerOptions peer_options(const std::string& topic, std::uint64_t count, const dds::ChannelQos& qos) {
  dds::test::PeerOptions o;
  o.domain = dds::test::domain_for_this_process();
  o.topic = dds::test::topic_for_this_process(topic);
  o.count = count;
  o.qos = qos;
  return o;
}

}  // namespace

TEST(DdsTwoProcesses, ValuesAndSequenceNumbersArriveIntact) {
  dds::ChannelQos qos;
  qos.history_depth = dds::ChannelQos::kKeepAll;
  qos.late_joiners_get_history = true;  // whenever the reader matches, it gets all from the first
  qos.period = 1ms;
  const auto o = peer_options("intact", 1000, qos);
  dds::Participant participant(o.domain);
  Feedback reader(participant, o.topic, qos, dds::End::reader);
  dds::test::PeerProcess peer(o);

  std::uint64_t received = 0;
  Stamped<control::FeedbackSample> out;
  while (received < o.count &&
         (reader.read_next(out, received) || (reader.wait(5s) && reader.read_next(out, received)))) {
    ++received;
    ASSERT_EQ(out.sequence, received);
    const control::FeedbackSample want = dds::test::peer_sample(received);
    ASSERT_EQ(out.value.measured_at, want.measured_at);
    ASSERT_EQ(out.value.error, want.error);
    ASSERT_EQ(out.value.output, want.output);
    ASSERT_EQ(out.value.actual, want.actual);
    ASSERT_EQ(out.value.active, want.active);
  }
  EXPECT_EQ(received, o.count);
  EXPECT_EQ(peer.wait(), 0);  // every value written and acknowledged
  EXPECT_EQ(reader.health().rejected, 0u);
}

TEST(DdsTwoProcesses, TheReaderSeesLivelinessLostWhenThePeerIsKilled) {
  const dds::ChannelQos qos = dds::feedback_qos(10ms);  // a lease of 3 periods: 30 ms
  const auto o = peer_options("killed", 0, qos);
  dds::Participant participant(o.domain);
  Feedback reader(participant, o.topic, qos, dds::End::reader);
  dds::test::PeerProcess peer(o);
  Stamped<control::FeedbackSample> out;
  ASSERT_TRUE(eventually([&] { return reader.health().alive_writers == 1 && reader.read_latest(out); }));

  const dds::ReaderHealth before = reader.health();
  peer.kill();
  EXPECT_EQ(peer.wait(), 128 + SIGKILL);
  // 100 leases (3 s): generous, and well short of the 10 s after which Cyclone would drop the
  // peer's participant anyway, so what is seen is the writer's lease expiring.
  EXPECT_TRUE(eventually(
      [&] {
        const dds::ReaderHealth h = reader.health();
        return h.alive_writers == 0 && h.liveliness_lost > before.liveliness_lost;
      },
      3s));
  EXPECT_GT(reader.health().deadlines_missed, before.deadlines_missed);
}
