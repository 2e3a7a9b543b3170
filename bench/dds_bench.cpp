// DDS (Cyclone, over loopback) as a channel transport: the one-way latency from a peer process
// (tests/dds/dds_peer) publishing 2000 FeedbackSamples at 4 ms to this process's reader, for the
// feedback channel's QoS (reliable) and the status channel's (best-effort), p50/p99/max as
// counters; and the cost of a write and a read_next between two participants of one process.
// The latency is the reader's CLOCK_MONOTONIC when read_next returns (woken by its waitset)
// minus the peer's just before it wrote: the same clock in both processes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "peer_process.hpp"
#include "workcell/dds/channel_transport.hpp"
#include "workcell/runtime/clock.hpp"

namespace {

using namespace workcell;
using namespace std::chrono_literals;
using Feedback = dds::ChannelTransport<control::FeedbackSample>;

double percentile_us(std::vector<double> latencies_ns, double p) {
  if (latencies_ns.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(latencies_ns.size() - 1));
  std::nth_element(latencies_ns.begin(), latencies_ns.begin() + static_cast<std::ptrdiff_t>(k), latencies_ns.end());
  return latencies_ns[k] / 1e3;
}

void OneWayLatencyBetweenProcesses(benchmark::State& state, dds::ChannelQos qos) {
  dds::test::PeerOptions o;
  o.domain = dds::test::domain_for_this_process();
  o.topic = dds::test::topic_for_this_process("latency_" + std::to_string(static_cast<int>(qos.reliability)));
  o.count = 2000;
  o.qos = qos;
  std::vector<double> latencies_ns;
  std::uint64_t first = 0, last = 0;
  int peer_status = -1;
  for (auto _ : state) {
    dds::Participant participant(o.domain);
    Feedback reader(participant, o.topic, qos, dds::End::reader);
    dds::test::PeerProcess peer(o);
    latencies_ns.clear();
    control::Stamped<control::FeedbackSample> out;
    // Until the peer's last value, or 1 s of silence (best-effort may lose the last one).
    while (last < o.count && (reader.read_next(out, last) || (reader.wait(1s) && reader.read_next(out, last)))) {
      const double now_s = static_cast<double>(runtime::monotonic_ns()) * 1e-9;
      latencies_ns.push_back((now_s - out.time) * 1e9);
      if (first == 0) first = out.sequence;
      last = out.sequence;
    }
    peer_status = peer.wait();
  }
  state.counters["received"] = static_cast<double>(latencies_ns.size());
  // first above 1: the reader discovered the writer after the writer had discovered it and started
  // (volatile only); last below the count: the end was lost; received below last − first + 1:
  // samples were lost in between (best-effort only).
  state.counters["first"] = static_cast<double>(first);
  state.counters["last"] = static_cast<double>(last);
  state.counters["peer_exit"] = peer_status;
  state.counters["p50_us"] = percentile_us(latencies_ns, 0.50);
  state.counters["p99_us"] = percentile_us(latencies_ns, 0.99);
  state.counters["max_us"] = percentile_us(latencies_ns, 1.0);
}

// Write then read_next of one value between two participants of this process: Cyclone's local
// delivery, without the network.
void WriteThenReadNextInProcess(benchmark::State& state) {
  dds::ChannelQos qos = dds::feedback_qos(4ms);
  dds::Participant a(dds::test::domain_for_this_process()), b(dds::test::domain_for_this_process());
  const std::string topic = dds::test::topic_for_this_process("in_process");
  Feedback writer(a, topic, qos, dds::End::writer), reader(b, topic, qos, dds::End::reader);
  dds::test::eventually([&] { return writer.matched() == 2; });
  std::uint64_t sequence = 0;
  control::Stamped<control::FeedbackSample> out;
  for (auto _ : state) {
    ++sequence;
    writer.write({dds::test::peer_sample(sequence), 0.0, sequence});
    benchmark::DoNotOptimize(reader.read_next(out, sequence - 1));
  }
}

}  // namespace

BENCHMARK_CAPTURE(OneWayLatencyBetweenProcesses, feedback_reliable, dds::feedback_qos(4ms))
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(OneWayLatencyBetweenProcesses, status_best_effort, dds::status_qos(4ms))
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(WriteThenReadNextInProcess);

BENCHMARK_MAIN();
