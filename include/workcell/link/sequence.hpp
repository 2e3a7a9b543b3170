#pragma once
// Sequencing of one stream (one peer's packets, docs/protocol.md): only a packet newer than the
// newest accepted one is accepted, since for a periodic state only the newest matters; older ones
// are told apart as duplicates, reordered or late with a window of the 64 newest sequence numbers,
// as IPsec's anti-replay window does. Sequence numbers are compared modulo 2³² (RFC 1982), so they
// may wrap. And the counters a receiver keeps of every packet it got.
#include <cstdint>

#include "workcell/link/wire.hpp"

namespace workcell::link {

enum class SequenceVerdict : std::uint8_t {
  accepted,
  duplicate,     // a sequence already seen: a copy or a replay
  out_of_order,  // older than the newest, not seen yet, within the window: overtaken
  late,          // older than the window (or 2³¹ away): too old to tell, dropped
};

class SequenceFilter {
 public:
  static constexpr std::uint32_t kWindow = 64;

  // Records the sequence when accepted, and when out of order (a second copy is a duplicate).
  SequenceVerdict check(std::uint32_t sequence);
  // The stream restarts (its sender's Hello): the next sequence is accepted whatever it is.
  void reset() { started_ = false; }
  bool started() const { return started_; }
  std::uint32_t newest() const { return newest_; }  // the newest accepted, when started

 private:
  bool started_ = false;
  std::uint32_t newest_ = 0;
  std::uint64_t seen_ = 0;  // bit k: newest_ − k was seen
};

// Of every datagram a receiver got: received = accepted + foreign + malformed + bad_checksum +
// wrong_version + duplicate + out_of_order + late.
struct LinkCounters {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::uint64_t foreign = 0;    // from another address than the peer's
  std::uint64_t malformed = 0;  // every decode rejection but the two below, and datagrams over kMaxPacketBytes
  std::uint64_t bad_checksum = 0;
  std::uint64_t wrong_version = 0;
  std::uint64_t duplicate = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t late = 0;

  // Each adds one datagram to received and to the counter of its fate.
  void count(DecodeStatus rejection);  // not ok
  void count(SequenceVerdict verdict);
  void count_foreign() { ++received, ++foreign; }
  std::uint64_t rejected() const { return received - accepted; }
  bool operator==(const LinkCounters&) const = default;
};

}  // namespace workcell::link
