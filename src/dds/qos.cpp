#include "workcell/dds/qos.hpp"

namespace workcell::dds {

namespace {

// A stream each of whose samples counts: a lost one is resent (on loopback within a fraction of a
// period) rather than skipped. The keep-last depth bounds the writer's history so it never
// blocks, and lets a read_next reader fall that many samples behind without losing one.
ChannelQos reliable_stream(std::chrono::nanoseconds period, int depth) {
  ChannelQos q;
  q.reliability = Reliability::reliable;
  q.history_depth = depth;
  q.period = period;
  return q;
}

}  // namespace

ChannelQos feedback_qos(std::chrono::nanoseconds period) {
  // Each result is an offset the path task holds until the next one, possibly many samples later;
  // a late joiner starts from the newest results, not from zero.
  ChannelQos q = reliable_stream(period, 8);
  q.late_joiners_get_history = true;
  return q;
}

ChannelQos counters_qos(std::chrono::nanoseconds period) {
  // The feedback task unwraps the 16-bit counters sample by sample and is released by them. A late
  // joiner has nothing to do with old counters.
  return reliable_stream(period, 8);
}

ChannelQos camera_qos(std::chrono::nanoseconds period) {
  // The vision task is released by each sample and follows the belt through them; a detection is
  // in one sample only. Depth 64: two robot periods of 1 ms sensor states.
  return reliable_stream(period, 64);
}

ChannelQos vision_qos(std::chrono::nanoseconds period) {
  // The link thread waits, while a part is being imaged, for the progress of the sample it sent
  // last; a lost one would be waited for until it is resent.
  return reliable_stream(period, 8);
}

ChannelQos status_qos(std::chrono::nanoseconds period) {
  ChannelQos q;
  // A latest-value stream: every sample supersedes the one before, so a lost status is replaced a
  // period later, and resending a stale one would only deliver it late.
  q.reliability = Reliability::best_effort;
  q.history_depth = 1;
  q.period = period;
  return q;
}

}  // namespace workcell::dds
