// The peer process of the two-process tests and of bench_dds (peer_process.hpp): publishes peer_sample(k)
// with sequence k = 1, 2, … on a topic through a control::Channel, once per period on absolute
// deadlines, stamped with CLOCK_MONOTONIC in s (the same clock in every process, so a reader can
// take the one-way latency). It starts once a reader has matched and, given a count, ends when
// every reliable reader has acknowledged it all. Exit status: 0 done, 2 no reader matched,
// 3 not acknowledged, 4 writes refused, 1 a bad argument or DDS failed.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>

#include "support.hpp"
#include "workcell/control/channel.hpp"
#include "workcell/dds/channel_transport.hpp"
#include "workcell/runtime/clock.hpp"

using namespace workcell;

int main(int argc, char** argv) {
  CLI::App app("publishes FeedbackSamples for the dds tests");
  dds::test::PeerOptions o;
  std::int64_t period_ns = 4'000'000;
  bool best_effort = false;
  app.add_option("--domain", o.domain)->required();
  app.add_option("--topic", o.topic)->required();
  app.add_option("--count", o.count, "0: until killed");
  app.add_option("--period-ns", period_ns);
  app.add_option("--depth", o.qos.history_depth, "0: keep all");
  app.add_option("--lease-periods", o.qos.lease_periods);
  app.add_flag("--best-effort", best_effort);
  app.add_flag("--transient-local", o.qos.late_joiners_get_history);
  CLI11_PARSE(app, argc, argv);
  o.qos.period = std::chrono::nanoseconds(period_ns);
  o.qos.reliability = best_effort ? dds::Reliability::best_effort : dds::Reliability::reliable;

  try {
    dds::Participant participant(o.domain);
    auto transport =
        std::make_unique<dds::ChannelTransport<control::FeedbackSample>>(participant, o.topic, o.qos, dds::End::writer);
    const auto& writer = *transport;
    control::Channel<control::FeedbackSample> channel;
    channel.use(std::move(transport));

    // Discovery takes a few ms on loopback; 10 s means the reader is not there.
    const std::int64_t give_up = runtime::monotonic_ns() + 10'000'000'000;
    while (writer.matched() == 0) {
      if (runtime::monotonic_ns() > give_up) return 2;
      runtime::sleep_until_ns(runtime::monotonic_ns() + 1'000'000);
    }
    const std::int64_t epoch = runtime::monotonic_ns();
    for (std::uint64_t k = 1; o.count == 0 || k <= o.count; ++k) {
      runtime::sleep_until_ns(epoch + static_cast<std::int64_t>(k) * period_ns);
      channel.publish(dds::test::peer_sample(k), static_cast<double>(runtime::monotonic_ns()) * 1e-9);
    }
    if (writer.write_failures() > 0) return 4;
    return writer.wait_for_acknowledgements(std::chrono::seconds(10)) ? 0 : 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dds_peer: {}\n", e.what());
    return 1;
  }
}
