#pragma once
// dds::Endpoint: the DDS entities of one end of a channel, whatever its payload: the topic, and
// either a writer, or a reader with the channel's history for read_next and a keep-last-1 reader
// beside it for read_latest (so read_latest sees the newest sample however deep the queue, and
// leaves the queue alone). Messages are the fixed-size C structs of messages.hpp, passed as
// pointers. Reads never block: they copy from the reader's cache.
#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "workcell/dds/participant.hpp"
#include "workcell/dds/qos.hpp"

namespace workcell::dds {

enum class End { writer, reader };

// What a reader end knows of its writers, kept up to date by Cyclone's listener thread.
struct ReaderHealth {
  std::uint32_t alive_writers = 0;     // matched writers alive now
  std::uint64_t liveliness_lost = 0;   // times a matched writer stopped being alive: its lease
                                       // expired, or it went away
  std::uint64_t deadlines_missed = 0;  // periods that ended without a new sample
  std::uint64_t rejected = 0;          // samples read_next discarded as invalid (messages.hpp)
};

class Endpoint {
 public:
  // Throws std::invalid_argument for an inconsistent QoS, std::runtime_error when DDS refuses.
  Endpoint(const Participant& participant, const dds_topic_descriptor_t& type, const std::string& topic,
           const ChannelQos& qos, End end);
  ~Endpoint();
  // Not movable: the listener holds this object's address.
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  // Writer end. False (and counted) when DDS refused or timed out.
  bool write(const void* message);
  std::uint64_t write_failures() const { return write_failures_.load(std::memory_order_relaxed); }
  // Until every matched reliable reader has acknowledged everything written; false on timeout.
  bool wait_for_acknowledgements(std::chrono::nanoseconds timeout) const;

  // Reader end: the oldest sample held, removed; false when there is none.
  bool take_next(void* message);
  // Reader end: the newest sample received, left in place; false when none has arrived.
  bool read_latest(void* message) const;
  // Reader end: waits until take_next has a sample; false on timeout.
  bool wait(std::chrono::nanoseconds timeout) const;
  ReaderHealth health() const;
  void count_rejected() { rejected_.fetch_add(1, std::memory_order_relaxed); }

  // The DDS entities of the other ends matched now: for a writer end the readers (two per reader
  // end), for a reader end the writers.
  std::uint32_t matched() const;

 private:
  void close();
  static void on_liveliness_changed(dds_entity_t reader, dds_liveliness_changed_status_t status, void* self);
  static void on_deadline_missed(dds_entity_t reader, dds_requested_deadline_missed_status_t status, void* self);

  End end_;
  std::size_t message_size_;
  dds_entity_t topic_ = 0;
  dds_entity_t writer_ = 0;
  dds_entity_t queue_ = 0;   // the reader with the channel's history
  dds_entity_t latest_ = 0;  // keep-last 1
  dds_entity_t waitset_ = 0;
  std::atomic<std::uint64_t> write_failures_{0};
  std::atomic<std::uint32_t> alive_writers_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
  std::atomic<std::uint64_t> deadlines_missed_{0};
  std::atomic<std::uint64_t> rejected_{0};
};

}  // namespace workcell::dds
