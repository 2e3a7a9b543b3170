#pragma once
// The thesis's joint data acquisition (section 2.4.2, appendix B): per joint an incremental encoder
// with channels A and B, a direction decoder that counts up when the channel of Table B.1 leads, and
// a 16-bit up/down counter (four cascaded LS193) with the Table 2.2 resolution. The controller reads
// the counters and unwraps them across +-32768 into joint angles.
#include <array>
#include <cstdint>

#include "workcell/robot/model.hpp"

namespace workcell::robot {

struct QuadratureState {
  bool a = false;
  bool b = false;
  bool operator==(const QuadratureState&) const = default;
};

// The A/B state after `edges` edges of a pulse train in which `lead` leads (x4 decoding: one count
// per edge). Moving backwards through the sequence makes the other channel lead. Inline, as the
// decoding below: JointCounters::follow() passes every edge of every fine step through them.
inline QuadratureState quadrature_state(std::int64_t edges, Channel lead) {
  const auto phase = ((edges % 4) + 4) % 4;
  const bool lead_on = phase == 1 || phase == 2;
  const bool lag_on = phase == 2 || phase == 3;
  return lead == Channel::a ? QuadratureState{lead_on, lag_on} : QuadratureState{lag_on, lead_on};
}

namespace detail {
// Position in the four-state cycle in which `lead` changes first: (lead, lag) = 00, 10, 11, 01.
inline int phase_of(QuadratureState s, Channel lead) {
  const bool lead_on = lead == Channel::a ? s.a : s.b;
  const bool lag_on = lead == Channel::a ? s.b : s.a;
  if (lead_on) return lag_on ? 2 : 1;
  return lag_on ? 3 : 0;
}

}  // namespace detail

// +1 when the transition prev -> next is one step with `lead` leading, -1 with it lagging, 0 when
// nothing changed. A jump of two steps (both channels changed at once) cannot be decoded: returns 0
// and sets `missed`.
inline int decode_direction(QuadratureState prev, QuadratureState next, Channel lead, bool& missed) {
  switch ((detail::phase_of(next, lead) - detail::phase_of(prev, lead) + 4) % 4) {
    case 1: return 1;
    case 3: return -1;
    case 2: missed = true; return 0;
    default: return 0;
  }
}

using CounterRegisters = std::array<std::uint16_t, kJoints>;

class JointCounters {
 public:
  explicit JointCounters(const std::array<Encoder, kJoints>& encoders);

  // Loads each counter with the count of `angles` (rad) and places the encoders there.
  void preset(const Joints& angles);
  // The encoders turn to `angles`; every edge of their pulse trains goes through the decoders.
  void follow(const Joints& angles);
  const CounterRegisters& registers() const { return registers_; }
  // Two's-complement reading of each counter.
  std::array<std::int16_t, kJoints> signed_counts() const;
  bool missed_edges() const { return missed_; }

 private:
  std::array<Encoder, kJoints> encoders_;
  std::array<std::int64_t, kJoints> edges_{};  // encoder positions
  CounterRegisters registers_{};
  bool missed_ = false;
};

// Reads the registers repeatedly and keeps the joint angles continuous across the 16-bit wrap
// (valid while a joint moves less than 32768 counts between two reads).
class CounterReader {
 public:
  CounterReader(const std::array<Encoder, kJoints>& encoders, const CounterRegisters& first);
  Joints read(const CounterRegisters& registers);
  Joints angles() const;

 private:
  std::array<Encoder, kJoints> encoders_;
  CounterRegisters last_{};
  std::array<std::int64_t, kJoints> counts_{};
};

}  // namespace workcell::robot
