#include "workcell/link/session.hpp"

#include <time.h>

#include <limits>

namespace workcell::link {
namespace {

std::uint64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::uint64_t>(now.tv_sec) * 1'000'000'000u + static_cast<std::uint64_t>(now.tv_nsec);
}

}  // namespace

ReceiveStatus Session::receive(Packet& out, std::chrono::nanoseconds timeout) {
  const Datagram datagram = endpoint_.receive(timeout);
  switch (datagram.status) {
    case Datagram::Status::timed_out: return ReceiveStatus::timed_out;
    case Datagram::Status::failed: return ReceiveStatus::failed;
    case Datagram::Status::foreign: counters_.count_foreign(); return ReceiveStatus::rejected;
    case Datagram::Status::truncated:
    case Datagram::Status::received: break;
  }
  if (datagram.from != peer_) {
    counters_.count_foreign();
    return ReceiveStatus::rejected;
  }
  if (datagram.status == Datagram::Status::truncated) {
    counters_.count(DecodeStatus::length_mismatch);  // longer than any packet
    return ReceiveStatus::rejected;
  }
  const DecodeStatus status = decode(datagram.bytes, out);
  if (status != DecodeStatus::ok) {
    counters_.count(status);
    return ReceiveStatus::rejected;
  }
  if (out.header.type == MessageType::hello) filter_.reset();  // the peer (re)starts its numbering
  const SequenceVerdict verdict = filter_.check(out.header.stamp.sequence);
  counters_.count(verdict);
  return verdict == SequenceVerdict::accepted ? ReceiveStatus::accepted : ReceiveStatus::rejected;
}

Stamp Session::next_stamp() {
  // 0 is never a sequence number: in the echo field it means none yet.
  last_sent_ = last_sent_ == std::numeric_limits<std::uint32_t>::max() ? 1 : last_sent_ + 1;
  return {last_sent_, monotonic_ns(), filter_.started() ? filter_.newest() : 0};
}

}  // namespace workcell::link
