#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "support.hpp"
#include "workcell/control/channel.hpp"
#include "workcell/dds/channel_transport.hpp"

using namespace workcell;
using namespace std::chrono_literals;
using control::Stamped;
using dds::test::eventually;
using dds::test::peer_sample;

namespace {

using Feedback = dds::ChannelTransport<control::FeedbackSample>;

dds::ChannelQos reliable(int depth) {
  dds::ChannelQos q;
  q.history_depth = depth;
  return q;
}

// One channel across two participants of this process.
struct Link {
  explicit Link(const std::string& topic, const dds::ChannelQos& qos)
      : a(dds::test::domain_for_this_process()),
        b(dds::test::domain_for_this_process()),
        writer(a, dds::test::topic_for_this_process(topic), qos, dds::End::writer),
        reader(b, dds::test::topic_for_this_process(topic), qos, dds::End::reader) {}
  void write(std::uint64_t k) { writer.write({peer_sample(k), static_cast<double>(k) * 1e-3, k}); }

  dds::Participant a, b;
  Feedback writer, reader;
};

// Reads with read_next until `count` values came or nothing did for a second.
std::vector<Stamped<control::FeedbackSample>> read_values(Feedback& reader, std::size_t count) {
  std::vector<Stamped<control::FeedbackSample>> values;
  Stamped<control::FeedbackSample> out;
  while (values.size() < count && (reader.read_next(out, 0) || (reader.wait(1s) && reader.read_next(out, 0))))
    values.push_back(out);
  return values;
}

void expect_sent(const Stamped<control::FeedbackSample>& s, std::uint64_t k) {
  const control::FeedbackSample want = peer_sample(k);
  EXPECT_EQ(s.sequence, k);
  EXPECT_EQ(s.time, static_cast<double>(k) * 1e-3);
  EXPECT_EQ(s.value.measured_at, want.measured_at);
  EXPECT_EQ(s.value.error, want.error);
  EXPECT_EQ(s.value.output, want.output);
  EXPECT_EQ(s.value.actual, want.actual);
  EXPECT_EQ(s.value.active, want.active);
}

}  // namespace

TEST(DdsTransport, ReliableKeepAllDeliversEveryValueInOrder) {
  Link link("keep_all", reliable(dds::ChannelQos::kKeepAll));
  ASSERT_TRUE(eventually([&] { return link.writer.matched() == 2 && link.reader.matched() == 1; }));
  for (std::uint64_t k = 1; k <= 1000; ++k) link.write(k);
  const auto values = read_values(link.reader, 1000);
  ASSERT_EQ(values.size(), 1000u);
  for (std::uint64_t k = 1; k <= 1000; ++k) expect_sent(values[k - 1], k);
  Stamped<control::FeedbackSample> out;
  EXPECT_FALSE(link.reader.read_next(out, 0));
  ASSERT_TRUE(link.reader.read_latest(out));
  EXPECT_EQ(out.sequence, 1000u);
  EXPECT_EQ(link.writer.write_failures(), 0u);
}

TEST(DdsTransport, KeepLastOneHoldsOnlyTheNewestValue) {
  Link link("keep_last_1", reliable(1));
  ASSERT_TRUE(eventually([&] { return link.writer.matched() == 2; }));
  for (std::uint64_t k = 1; k <= 10; ++k) link.write(k);
  Stamped<control::FeedbackSample> out;
  ASSERT_TRUE(eventually([&] { return link.reader.read_latest(out) && out.sequence == 10; }));
  ASSERT_TRUE(link.reader.read_next(out, 0));
  expect_sent(out, 10);
  EXPECT_FALSE(link.reader.read_next(out, 0));
  ASSERT_TRUE(link.reader.read_latest(out));  // read_latest still has it
  EXPECT_EQ(out.sequence, 10u);
}

TEST(DdsTransport, KeepLastNHoldsTheNewestNInOrder) {
  Link link("keep_last_4", reliable(4));
  ASSERT_TRUE(eventually([&] { return link.writer.matched() == 2; }));
  for (std::uint64_t k = 1; k <= 10; ++k) link.write(k);
  Stamped<control::FeedbackSample> out;
  ASSERT_TRUE(eventually([&] { return link.reader.read_latest(out) && out.sequence == 10; }));
  const auto values = read_values(link.reader, 4);
  ASSERT_EQ(values.size(), 4u);
  for (std::uint64_t k = 7; k <= 10; ++k) expect_sent(values[k - 7], k);
  EXPECT_FALSE(link.reader.read_next(out, 0));  // 1 … 6 were dropped
}

TEST(DdsTransport, ReadNextSkipsWhatTheReaderHasSeenAndReadLatestConsumesNothing) {
  Link link("skip_seen", reliable(dds::ChannelQos::kKeepAll));
  ASSERT_TRUE(eventually([&] { return link.writer.matched() == 2; }));
  for (std::uint64_t k = 1; k <= 5; ++k) link.write(k);
  Stamped<control::FeedbackSample> out;
  ASSERT_TRUE(eventually([&] { return link.reader.read_latest(out) && out.sequence == 5; }));
  ASSERT_TRUE(link.reader.read_next(out, 3));
  EXPECT_EQ(out.sequence, 4u);
  ASSERT_TRUE(link.reader.read_next(out, 4));
  EXPECT_EQ(out.sequence, 5u);
}

TEST(DdsTransport, ALateReaderGetsTheFeedbackHistory) {
  dds::Participant a(dds::test::domain_for_this_process());
  const dds::ChannelQos qos = dds::feedback_qos(4ms);
  Feedback writer(a, dds::test::topic_for_this_process("late_joiner"), qos, dds::End::writer);
  for (std::uint64_t k = 1; k <= 10; ++k) writer.write({peer_sample(k), static_cast<double>(k) * 1e-3, k});
  dds::Participant b(dds::test::domain_for_this_process());
  Feedback reader(b, dds::test::topic_for_this_process("late_joiner"), qos, dds::End::reader);
  const auto values = read_values(reader, 8);
  ASSERT_EQ(values.size(), 8u);  // the writer keeps the last 8
  for (std::uint64_t k = 3; k <= 10; ++k) expect_sent(values[k - 3], k);
  Stamped<control::FeedbackSample> out;
  EXPECT_FALSE(reader.read_next(out, 0));
}

TEST(DdsTransport, CarriesCycleStatusThroughAChannel) {
  dds::Participant a(dds::test::domain_for_this_process());
  dds::Participant b(dds::test::domain_for_this_process());
  const std::string topic = dds::test::topic_for_this_process("status");
  control::Channel<control::CycleStatus> sent, received;
  sent.use(
      std::make_unique<dds::ChannelTransport<control::CycleStatus>>(a, topic, dds::status_qos(4ms), dds::End::writer));
  auto transport =
      std::make_unique<dds::ChannelTransport<control::CycleStatus>>(b, topic, dds::status_qos(4ms), dds::End::reader);
  const auto& reader = *transport;
  received.use(std::move(transport));
  ASSERT_TRUE(eventually([&] { return reader.matched() == 1; }));

  control::CycleStatus status;
  status.phase = control::CyclePhase::synchronise;
  status.command = Vec3(0.3, 0.1, -0.2);
  status.command_rotation = 0.35;
  status.belt_innovation = -2e-5;
  status.part = Vec3(0.25, 0.1, -0.2);
  status.belt_speed = 0.1;
  sent.publish(status, 0.5);
  std::optional<Stamped<control::CycleStatus>> latest;
  ASSERT_TRUE(eventually([&] { return (latest = received.latest()).has_value(); }));
  EXPECT_EQ(latest->sequence, 1u);
  EXPECT_EQ(latest->time, 0.5);
  EXPECT_EQ(latest->value.phase, control::CyclePhase::synchronise);
  EXPECT_EQ(latest->value.command, Vec3(0.3, 0.1, -0.2));
  EXPECT_EQ(latest->value.command_rotation, 0.35);
  EXPECT_EQ(latest->value.belt_innovation, -2e-5);
  ASSERT_TRUE(latest->value.part);
  EXPECT_EQ(*latest->value.part, Vec3(0.25, 0.1, -0.2));
  EXPECT_EQ(latest->value.belt_speed, 0.1);

  status.phase = control::CyclePhase::ret;
  status.part.reset();
  sent.publish(status, 0.504);
  control::Reader<control::CycleStatus> fresh(received);
  ASSERT_TRUE(eventually([&] { return (latest = fresh.fresh()).has_value(); }));
  EXPECT_EQ(latest->sequence, 2u);
  EXPECT_EQ(latest->value.phase, control::CyclePhase::ret);
  EXPECT_FALSE(latest->value.part);
}

TEST(DdsTransport, ReadNextDiscardsAndCountsAnInvalidMessage) {
  const std::string topic = dds::test::topic_for_this_process("invalid");
  const dds::ChannelQos qos = reliable(dds::ChannelQos::kKeepAll);
  dds::Participant a(dds::test::domain_for_this_process());
  dds::Participant b(dds::test::domain_for_this_process());
  // A raw writer: no ChannelTransport would send a phase CyclePhase does not have.
  dds::Endpoint writer(a, dds::Message<control::CycleStatus>::type(), topic, qos, dds::End::writer);
  dds::ChannelTransport<control::CycleStatus> reader(b, topic, qos, dds::End::reader);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 2; }));
  workcell_dds_CycleStatusMsg m = dds::to_message(Stamped<control::CycleStatus>{{}, 0.1, 1});
  m.phase = 99;
  writer.write(&m);
  m = dds::to_message(Stamped<control::CycleStatus>{{}, 0.2, 2});
  writer.write(&m);
  Stamped<control::CycleStatus> out;
  ASSERT_TRUE(eventually([&] { return reader.read_next(out, 0); }));
  EXPECT_EQ(out.sequence, 2u);
  EXPECT_EQ(reader.health().rejected, 1u);
}

TEST(DdsTransport, CountsDeadlinesMissedWhenTheWriterFallsSilent) {
  dds::ChannelQos qos = reliable(1);
  qos.period = 5ms;
  Link link("deadline", qos);
  ASSERT_TRUE(eventually([&] { return link.writer.matched() == 2; }));
  link.write(1);
  EXPECT_TRUE(eventually([&] { return link.reader.health().deadlines_missed >= 2; }));
}

TEST(DdsTransport, SeesAWriterGoAway) {
  const dds::ChannelQos qos = reliable(1);  // no period, an infinite lease: only the deletion counts
  const std::string topic = dds::test::topic_for_this_process("writer_goes");
  dds::Participant a(dds::test::domain_for_this_process());
  Feedback reader(a, topic, qos, dds::End::reader);
  {
    dds::Participant b(dds::test::domain_for_this_process());
    Feedback writer(b, topic, qos, dds::End::writer);
    ASSERT_TRUE(eventually([&] { return reader.health().alive_writers == 1; }));
    EXPECT_EQ(reader.health().liveliness_lost, 0u);
  }
  EXPECT_TRUE(eventually([&] { return reader.health().alive_writers == 0; }));
  EXPECT_EQ(reader.health().liveliness_lost, 1u);
}

TEST(DdsParticipant, IgnoresTheEnvironmentsConfiguration) {
  // A configuration no domain can be made with: were it read, the participant would fail.
  const char* before = std::getenv("CYCLONEDDS_URI");
  const std::optional<std::string> saved = before ? std::optional<std::string>(before) : std::nullopt;
  setenv("CYCLONEDDS_URI",
         "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"no-such-nic\"/>"
         "</Interfaces></General></Domain></CycloneDDS>",
         1);
  std::optional<Link> link;
  EXPECT_NO_THROW(link.emplace("environment", reliable(1)));
  if (saved)
    setenv("CYCLONEDDS_URI", saved->c_str(), 1);
  else
    unsetenv("CYCLONEDDS_URI");
  ASSERT_TRUE(link);
  ASSERT_TRUE(eventually([&] { return link->writer.matched() == 2; }));
  link->write(1);
  Stamped<control::FeedbackSample> out;
  EXPECT_TRUE(eventually([&] { return link->reader.read_latest(out); }));
}

TEST(DdsParticipant, RefusesADomainIdAboveTheMaximum) {
  try {
    dds::Participant p(dds::kMaxDomainId + 1);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "DDS domain id 231 is above 230");
  }
}

TEST(DdsTransport, RefusesALeaseOfNoPeriods) {
  dds::Participant p(dds::test::domain_for_this_process());
  dds::ChannelQos qos;
  qos.lease_periods = 0;
  try {
    Feedback t(p, "bad_lease", qos, dds::End::reader);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "topic 'bad_lease': lease of 0 periods, not at least 1");
  }
}
