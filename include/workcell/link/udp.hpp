#pragma once
// A UDP socket on 127.0.0.1 for the link. The link runs on loopback only: an address is a port of
// 127.0.0.1 and nothing else can be named (parse() refuses any other host), the socket binds
// 127.0.0.1, sends only to 127.0.0.1, and a datagram from any other source is reported as foreign.
// Receiving fills a buffer owned by the endpoint: nothing is allocated per datagram.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "workcell/link/wire.hpp"

namespace workcell::link {

struct LoopbackAddress {
  std::uint16_t port = 0;  // 0 when binding: an ephemeral port
  // "127.0.0.1:PORT". Any other host (a name, another IPv4 address, IPv6) throws
  // std::invalid_argument saying the link runs on 127.0.0.1 only; so does a bad port.
  static LoopbackAddress parse(std::string_view text);
  bool operator==(const LoopbackAddress&) const = default;
};
std::string to_string(const LoopbackAddress& address);

struct Datagram {
  enum class Status : std::uint8_t {
    received,
    truncated,  // larger than kMaxPacketBytes: `bytes` holds its start
    foreign,    // not from 127.0.0.1: `bytes` is empty
    timed_out,
    failed,  // UdpEndpoint::last_error() says why
  };
  Status status = Status::timed_out;
  std::span<const std::byte> bytes;  // in the endpoint's buffer, valid until its next receive
  LoopbackAddress from;
};

enum class SendStatus : std::uint8_t {
  sent,
  invalid_message,  // encode() refused it (Session::send)
  buffer_full,      // the socket's send buffer is full: dropped, as the network might have
  failed,           // UdpEndpoint::last_error() says why
};

class UdpEndpoint {
 public:
  // Binds 127.0.0.1:local.port, non-blocking. Throws std::system_error when it cannot (set-up).
  explicit UdpEndpoint(LoopbackAddress local);
  ~UdpEndpoint();
  UdpEndpoint(const UdpEndpoint&) = delete;
  UdpEndpoint& operator=(const UdpEndpoint&) = delete;

  // The bound address, with the port the system chose for port 0.
  LoopbackAddress local() const { return local_; }
  // The next datagram, waiting for one up to `timeout` (0: only what has arrived).
  Datagram receive(std::chrono::nanoseconds timeout);
  SendStatus send_to(const LoopbackAddress& peer, std::span<const std::byte> bytes);
  int last_error() const { return last_error_; }  // errno of the last failed receive or send

 private:
  int socket_ = -1;
  LoopbackAddress local_;
  int last_error_ = 0;
  std::array<std::byte, kMaxPacketBytes> buffer_{};
};

}  // namespace workcell::link
