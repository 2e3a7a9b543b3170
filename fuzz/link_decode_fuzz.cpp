// libFuzzer target for the link's decoder (scripts/fuzz). Any input must be decoded without a
// crash, an out-of-bounds read or undefined behaviour (ASan, UBSan), and an accepted packet must be
// canonical: encoding what was decoded gives back the same bytes.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "workcell/link/wire.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

// Nearly every mutation of a packet breaks its length or checksum, so the decoder would rarely get
// past them: three mutants in four are resealed (length and CRC made to fit) to reach the payload
// checks, the fourth is left as it is for the framing checks.
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  using namespace workcell::link;
  size = LLVMFuzzerMutate(data, size, max_size);
  if (seed % 4 == 0 || size < kHeaderBytes + kChecksumBytes) return size;
  const std::size_t checked = size - kChecksumBytes;
  const std::size_t payload = checked - kHeaderBytes;  // cut to 16 bits below: a mismatch, also worth a try
  data[8] = static_cast<std::uint8_t>(payload), data[9] = static_cast<std::uint8_t>(payload >> 8);
  const std::uint32_t crc = checksum(std::as_bytes(std::span(data, checked)));
  for (std::size_t i = 0; i < kChecksumBytes; ++i) data[checked + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace workcell::link;
  const auto packet_bytes = std::as_bytes(std::span(data, size));
  Packet packet;
  if (decode(packet_bytes, packet) != DecodeStatus::ok) return 0;
  std::array<std::byte, kMaxPacketBytes> again{};
  const std::size_t n = encode(packet.header.stamp, packet.message, again);
  if (n != size || !std::equal(again.begin(), again.begin() + static_cast<std::ptrdiff_t>(n), packet_bytes.begin()))
    __builtin_trap();
  return 0;
}
