#include "workcell/line/object_queue.hpp"

#include <algorithm>
#include <stdexcept>

namespace workcell::line {

EncoderCounter::EncoderCounter(int bits, double resolution)
    : bits_(bits), mask_((1ULL << std::clamp(bits, 2, 63)) - 1), resolution_(resolution) {
  if (bits < 2 || bits > 63) throw std::invalid_argument("an encoder counter has 2 to 63 bits");
  if (!(resolution > 0)) throw std::invalid_argument("an encoder's resolution is positive");
}

std::uint64_t EncoderCounter::reading(std::int64_t counts) const { return static_cast<std::uint64_t>(counts) & mask_; }

std::int64_t EncoderCounter::counts_between(std::uint64_t from, std::uint64_t to) const {
  const std::uint64_t difference = (to - from) & mask_;
  const std::uint64_t half = 1ULL << (bits_ - 1);
  return difference >= half ? static_cast<std::int64_t>(difference) - static_cast<std::int64_t>(mask_ + 1)
                            : static_cast<std::int64_t>(difference);
}

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::served: return "served";
    case Outcome::missed: return "missed";
    case Outcome::rejected: return "rejected";
  }
  return "?";
}

double ObjectQueue::position(const QueueEntry& entry, std::uint64_t reading) const {
  return entry.capture_position +
         static_cast<double>(counter_.counts_between(entry.capture_reading, reading)) * counter_.resolution();
}

const QueueEntry* ObjectQueue::find(int id) const {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [id](const auto& e) { return e.id == id; });
  return it == entries_.end() ? nullptr : &*it;
}

std::optional<Departure> ObjectQueue::remove(int id, Outcome outcome, std::string reason, double time,
                                             std::uint64_t reading) {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [id](const auto& e) { return e.id == id; });
  if (it == entries_.end()) return std::nullopt;
  Departure departure{std::move(*it), outcome, std::move(reason), time, 0.0};
  departure.position = position(departure.entry, reading);
  entries_.erase(it);
  return departure;
}

}  // namespace workcell::line
