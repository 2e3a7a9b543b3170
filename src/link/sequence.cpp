#include "workcell/link/sequence.hpp"

namespace workcell::link {

SequenceVerdict SequenceFilter::check(std::uint32_t sequence) {
  if (!started_) {
    started_ = true;
    newest_ = sequence;
    seen_ = 1;
    return SequenceVerdict::accepted;
  }
  // Modulo 2³²: ahead when fewer than 2³¹ steps forward (RFC 1982).
  const std::uint32_t ahead = sequence - newest_;
  if (ahead == 0) return SequenceVerdict::duplicate;
  if (ahead < 0x8000'0000u) {
    seen_ = (ahead >= kWindow ? 0 : seen_ << ahead) | 1;
    newest_ = sequence;
    return SequenceVerdict::accepted;
  }
  const std::uint32_t age = newest_ - sequence;
  if (age >= kWindow) return SequenceVerdict::late;
  const std::uint64_t bit = std::uint64_t{1} << age;
  if (seen_ & bit) return SequenceVerdict::duplicate;
  seen_ |= bit;
  return SequenceVerdict::out_of_order;
}

void LinkCounters::count(DecodeStatus rejection) {
  ++received;
  switch (rejection) {
    case DecodeStatus::bad_checksum: ++bad_checksum; break;
    case DecodeStatus::wrong_version: ++wrong_version; break;
    default: ++malformed; break;
  }
}

void LinkCounters::count(SequenceVerdict verdict) {
  ++received;
  switch (verdict) {
    case SequenceVerdict::accepted: ++accepted; break;
    case SequenceVerdict::duplicate: ++duplicate; break;
    case SequenceVerdict::out_of_order: ++out_of_order; break;
    case SequenceVerdict::late: ++late; break;
  }
}

}  // namespace workcell::link
