#pragma once
// One side of a link with one peer, over an endpoint: numbers and stamps the packets it sends, and
// of the datagrams it receives accepts only valid packets from the peer that are newer than the
// last (SequenceFilter), counting every other one by its fate (LinkCounters). A Hello from the peer
// restarts its stream. Nothing is allocated per packet.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>

#include "workcell/link/sequence.hpp"
#include "workcell/link/udp.hpp"
#include "workcell/link/wire.hpp"

namespace workcell::link {

enum class ReceiveStatus : std::uint8_t {
  accepted,   // `out` holds the packet
  rejected,   // a datagram came and was dropped: see counters()
  timed_out,  // nothing came
  failed,     // the endpoint's last_error() says why
};

class Session {
 public:
  Session(UdpEndpoint& endpoint, LoopbackAddress peer) : endpoint_(endpoint), peer_(peer) {}

  // Sends the message stamped with the next sequence number, the time and the echo.
  template <class M>
  SendStatus send(const M& message) {
    const std::size_t n = encode(next_stamp(), message, send_buffer_);
    if (n == 0) return SendStatus::invalid_message;
    return endpoint_.send_to(peer_, std::span<const std::byte>(send_buffer_).first(n));
  }

  // Takes one datagram, waiting for it up to `timeout`.
  ReceiveStatus receive(Packet& out, std::chrono::nanoseconds timeout);

  const LinkCounters& counters() const { return counters_; }
  const SequenceFilter& filter() const { return filter_; }
  // The last sequence number sent, 0 before the first.
  std::uint32_t last_sent() const { return last_sent_; }

 private:
  Stamp next_stamp();

  UdpEndpoint& endpoint_;
  LoopbackAddress peer_;
  SequenceFilter filter_;
  LinkCounters counters_;
  std::uint32_t last_sent_ = 0;
  std::array<std::byte, kMaxPacketBytes> send_buffer_{};
};

}  // namespace workcell::link
