#pragma once
// The object queue of a conveyor-tracking line (docs/line.md): the vision task turns every
// observed part into an entry (id, type, pose, the belt encoder's reading at the capture), and from
// then on the entry's position comes from the encoder alone, correct across the counter's wrap.
// An entry leaves when it is served, when it has passed the last robot's window (missed) or when
// vision rejects it, each with its reason.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace workcell::line {

// An encoder counter of `bits` bits (a real counter card's width): it reads the travel modulo 2^bits.
class EncoderCounter {
 public:
  EncoderCounter(int bits, double resolution);  // resolution: m per count; bits in [2, 63]
  // The counter's reading after `counts` counts of travel from zero (negative: backwards).
  std::uint64_t reading(std::int64_t counts) const;
  // The travel from reading `from` to reading `to`, in counts: the difference modulo 2^bits taken
  // in [-2^(bits-1), 2^(bits-1)), so it is right across a wrap while less than half a wrap passed.
  std::int64_t counts_between(std::uint64_t from, std::uint64_t to) const;
  double resolution() const { return resolution_; }
  std::uint64_t modulus_mask() const { return mask_; }

 private:
  int bits_;
  std::uint64_t mask_;
  double resolution_;
};

struct QueueEntry {
  int id = 0;
  std::string type;
  double capture_position = 0.0;      // m, belt frame: along the belt from the camera station line at the capture
  double lateral = 0.0;               // m, across the belt
  double theta = 0.0;                 // rad
  std::uint64_t capture_reading = 0;  // the encoder counter at the capture
};

enum class Outcome { served, missed, rejected };
const char* to_string(Outcome outcome);

struct Departure {
  QueueEntry entry;
  Outcome outcome = Outcome::served;
  std::string reason;
  double time = 0.0;      // s
  double position = 0.0;  // m, belt frame, from the encoder then
};

class ObjectQueue {
 public:
  explicit ObjectQueue(EncoderCounter counter) : counter_(counter) {}

  void add(QueueEntry entry) { entries_.push_back(std::move(entry)); }
  // Where the entry is now, m along the belt from the camera station line, from the encoder.
  double position(const QueueEntry& entry, std::uint64_t reading) const;
  const QueueEntry* find(int id) const;
  // Takes the entry out with its outcome; none when it is not in the queue. The queue keeps no
  // record of what left, so a long line's queue holds only the parts on the belt.
  std::optional<Departure> remove(int id, Outcome outcome, std::string reason, double time, std::uint64_t reading);
  const std::vector<QueueEntry>& entries() const { return entries_; }
  const EncoderCounter& counter() const { return counter_; }

 private:
  EncoderCounter counter_;
  std::vector<QueueEntry> entries_;
};

}  // namespace workcell::line
