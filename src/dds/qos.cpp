#include "workcell/dds/qos.hpp"

namespace workcell::dds {

ChannelQos feedback_qos(std::chrono::nanoseconds period) {
  ChannelQos q;
  // Each result is an offset the path task holds until the next one, possibly many samples later:
  // a lost one is resent (on loopback within a fraction of a period) rather than skipped. Depth 8
  // bounds the writer's history so it never blocks, and lets a read_next reader fall a few results
  // behind without losing one; a late joiner starts from the newest results, not from zero.
  q.reliability = Reliability::reliable;
  q.history_depth = 8;
  q.late_joiners_get_history = true;
  q.period = period;
  return q;
}

ChannelQos counters_qos(std::chrono::nanoseconds period) {
  ChannelQos q;
  // The feedback task unwraps the 16-bit counters sample by sample and is released by them: a lost
  // sample is resent rather than skipped. A late joiner has nothing to do with old counters.
  q.reliability = Reliability::reliable;
  q.history_depth = 8;
  q.period = period;
  return q;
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
