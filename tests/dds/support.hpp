#pragma once
// What the dds tests, their peer process (dds_peer.cpp) and bench_dds share: a domain id per
// process, what the peer publishes and how it is asked to, and waiting for what another thread or
// process does.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "workcell/control/feedback_sample.hpp"
#include "workcell/dds/participant.hpp"
#include "workcell/dds/qos.hpp"

namespace workcell::dds::test {

// A domain per process, so that tests and benchmarks running at the same time (in other build
// trees too) do not meet; 0, the default domain of other DDS programs, is left out. Two processes
// can still get the same domain, so topic names carry the process id as well.
inline std::uint32_t domain_for_this_process() { return 1 + static_cast<std::uint32_t>(getpid()) % kMaxDomainId; }
inline std::string topic_for_this_process(const std::string& name) { return name + "_" + std::to_string(getpid()); }

// The k-th value the peer publishes (sequence k): every field depends on k, so a value that
// arrives mixed up or under the wrong sequence number is seen.
inline control::FeedbackSample peer_sample(std::uint64_t k) {
  const double x = static_cast<double>(k);
  control::FeedbackSample s;
  s.measured_at = x * 1e-3;
  s.error = -x * 1e-6;
  s.output = x * 2e-6;
  s.actual = Vec3(x, -x, 0.5 * x);
  s.active = k % 2 == 0;
  return s;
}

// Polls `done` every millisecond until it holds (true) or `timeout` has passed (false). DDS delivers
// from its own threads and other processes: the tests wait for the outcome, with a timeout that is
// a generous failure bound, never a measurement.
template <class Predicate>
bool eventually(Predicate done, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

struct PeerOptions {
  std::uint32_t domain = 0;
  std::string topic;
  std::uint64_t count = 0;  // samples to publish; 0: until killed
  ChannelQos qos;
};

}  // namespace workcell::dds::test
