#include "workcell/link/udp.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <stdexcept>
#include <system_error>

namespace workcell::link {
namespace {

constexpr std::uint32_t kLoopbackHost = 0x7F00'0001;  // 127.0.0.1

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(kLoopbackHost);
  return address;
}

timespec to_timespec(std::chrono::nanoseconds t) {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(t);
  return {static_cast<time_t>(s.count()), static_cast<long>((t - s).count())};
}

}  // namespace

LoopbackAddress LoopbackAddress::parse(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos)
    throw std::invalid_argument(fmt::format("link address '{}': expected 127.0.0.1:PORT", text));
  if (text.substr(0, colon) != "127.0.0.1")
    throw std::invalid_argument(
        fmt::format("link address '{}' refused: the link runs on 127.0.0.1 only, never on another address", text));
  const auto digits = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (digits.empty() || error != std::errc{} || end != digits.data() + digits.size() || port > 0xFFFF)
    throw std::invalid_argument(fmt::format("link address '{}': the port must be a number from 0 to 65535", text));
  return {static_cast<std::uint16_t>(port)};
}

std::string to_string(const LoopbackAddress& address) { return fmt::format("127.0.0.1:{}", address.port); }

UdpEndpoint::UdpEndpoint(LoopbackAddress local) {
  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (socket_ < 0) throw std::system_error(errno, std::generic_category(), "link: cannot open a UDP socket");
  sockaddr_in address = loopback(local.port);
  socklen_t length = sizeof address;
  if (::bind(socket_, reinterpret_cast<const sockaddr*>(&address), length) != 0 ||
      ::getsockname(socket_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    const int error = errno;
    ::close(socket_);
    throw std::system_error(error, std::generic_category(), "link: cannot bind " + to_string(local));
  }
  local_.port = ntohs(address.sin_port);
}

UdpEndpoint::~UdpEndpoint() { ::close(socket_); }

Datagram UdpEndpoint::receive(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  Datagram out;
  for (;;) {
    sockaddr_in from{};
    socklen_t length = sizeof from;
    // MSG_TRUNC: the datagram's whole size, even when the buffer held only its start.
    const ssize_t n =
        ::recvfrom(socket_, buffer_.data(), buffer_.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &length);
    if (n >= 0) {
      if (from.sin_family != AF_INET || from.sin_addr.s_addr != htonl(kLoopbackHost)) {
        out.status = Datagram::Status::foreign;
        return out;
      }
      const auto size = static_cast<std::size_t>(n);
      out.status = size > buffer_.size() ? Datagram::Status::truncated : Datagram::Status::received;
      out.bytes = std::span<const std::byte>(buffer_).first(std::min(size, buffer_.size()));
      out.from.port = ntohs(from.sin_port);
      return out;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      last_error_ = errno;
      out.status = Datagram::Status::failed;
      return out;
    }
    const auto remaining = deadline - std::chrono::steady_clock::now();
    if (remaining <= std::chrono::nanoseconds::zero()) return out;  // timed out
    pollfd wait{socket_, POLLIN, 0};
    const timespec limit = to_timespec(std::chrono::duration_cast<std::chrono::nanoseconds>(remaining));
    if (::ppoll(&wait, 1, &limit, nullptr) < 0 && errno != EINTR) {
      last_error_ = errno;
      out.status = Datagram::Status::failed;
      return out;
    }
  }
}

SendStatus UdpEndpoint::send_to(const LoopbackAddress& peer, std::span<const std::byte> bytes) {
  const sockaddr_in to = loopback(peer.port);
  for (;;) {
    if (::sendto(socket_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) >= 0)
      return SendStatus::sent;
    if (errno == EINTR) continue;
    last_error_ = errno;
    return errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS ? SendStatus::buffer_full : SendStatus::failed;
  }
}

}  // namespace workcell::link
