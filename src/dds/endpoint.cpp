#include "workcell/dds/endpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <memory>
#include <stdexcept>

namespace workcell::dds {

namespace {

using Qos = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

void check(const ChannelQos& q, const std::string& topic) {
  if (q.history_depth < 0)
    throw std::invalid_argument(fmt::format("topic '{}': history depth {} is negative", topic, q.history_depth));
  if (q.period.count() < 0)
    throw std::invalid_argument(fmt::format("topic '{}': period {} ns is negative", topic, q.period.count()));
  if (q.lease_periods < 1)
    throw std::invalid_argument(fmt::format("topic '{}': lease of {} periods, not at least 1", topic, q.lease_periods));
}

Qos make_qos(const ChannelQos& q) {
  Qos qos(dds_create_qos(), &dds_delete_qos);
  const bool periodic = q.period.count() > 0;
  const dds_duration_t period = q.period.count();
  // How long a reliable write may block when unacknowledged samples fill the writer's history
  // (only a keep-all one can fill): never past the next release.
  dds_qset_reliability(qos.get(),
                       q.reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       periodic ? period : DDS_MSECS(100));
  const dds_history_kind_t history =
      q.history_depth == ChannelQos::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  dds_qset_history(qos.get(), history, q.history_depth);
  dds_qset_durability(qos.get(), q.late_joiners_get_history ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  // What a transient-local writer keeps for late joiners is the durability service's history
  // (default: the last sample only), not the writer's: make it the same.
  dds_qset_durability_service(qos.get(), 0, history, q.history_depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  dds_qset_deadline(qos.get(), periodic ? period : DDS_INFINITY);
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, periodic ? q.lease_periods * period : DDS_INFINITY);
  return qos;
}

dds_entity_t created(dds_entity_t entity, const char* what, const std::string& topic) {
  if (entity < 0)
    throw std::runtime_error(
        fmt::format("cannot create the DDS {} of topic '{}': {}", what, topic, dds_strretcode(entity)));
  return entity;
}

}  // namespace

Endpoint::Endpoint(const Participant& participant, const dds_topic_descriptor_t& type, const std::string& topic,
                   const ChannelQos& qos, End end)
    : end_(end), message_size_(type.m_size) {
  check(qos, topic);
  // Samples are copied as bytes (read_latest): no strings or sequences, whose storage DDS owns.
  if (!(type.m_flagset & DDS_TOPIC_FIXED_SIZE))
    throw std::invalid_argument(fmt::format("topic '{}': {} is not a fixed-size type", topic, type.m_typename));
  try {
    topic_ = created(dds_create_topic(participant.handle(), &type, topic.c_str(), nullptr, nullptr), "topic", topic);
    const Qos channel = make_qos(qos);
    if (end == End::writer) {
      writer_ = created(dds_create_writer(participant.handle(), topic_, channel.get(), nullptr), "writer", topic);
      return;
    }
    const std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)> listener(dds_create_listener(this),
                                                                                   &dds_delete_listener);
    dds_lset_liveliness_changed(listener.get(), on_liveliness_changed);
    dds_lset_requested_deadline_missed(listener.get(), on_deadline_missed);
    queue_ = created(dds_create_reader(participant.handle(), topic_, channel.get(), listener.get()), "reader", topic);
    // The latest-value reader asks for no deadline or lease: the queue's reader watches those.
    const Qos latest(dds_create_qos(), &dds_delete_qos);
    dds_copy_qos(latest.get(), channel.get());
    dds_qset_history(latest.get(), DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_deadline(latest.get(), DDS_INFINITY);
    dds_qset_liveliness(latest.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
    latest_ = created(dds_create_reader(participant.handle(), topic_, latest.get(), nullptr), "reader", topic);
    waitset_ = created(dds_create_waitset(participant.handle()), "waitset", topic);
    const dds_entity_t ready = created(dds_create_readcondition(queue_, DDS_ANY_STATE), "read condition", topic);
    if (const dds_return_t r = dds_waitset_attach(waitset_, ready, 0); r < 0)
      throw std::runtime_error(fmt::format("cannot wait for topic '{}': {}", topic, dds_strretcode(r)));
  } catch (...) {
    close();
    throw;
  }
}

Endpoint::~Endpoint() { close(); }

void Endpoint::close() {
  // Readers first: deleting one waits for its listener to return, so none runs on a dead object.
  for (dds_entity_t* e : {&waitset_, &queue_, &latest_, &writer_, &topic_})
    if (*e > 0) {
      dds_delete(*e);
      *e = 0;
    }
}

bool Endpoint::write(const void* message) {
  if (dds_write(writer_, message) == DDS_RETCODE_OK) return true;
  write_failures_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool Endpoint::wait_for_acknowledgements(std::chrono::nanoseconds timeout) const {
  return dds_wait_for_acks(writer_, timeout.count()) == DDS_RETCODE_OK;
}

bool Endpoint::take_next(void* message) {
  void* samples[1] = {message};  // DDS copies into the caller's struct
  dds_sample_info_t info;
  while (dds_take(queue_, samples, &info, 1, 1) == 1)
    if (info.valid_data) return true;  // else only news of the writer's state: skip it
  return false;
}

bool Endpoint::read_latest(void* message) const {
  // The keep-last-1 reader holds the newest sample and perhaps, after it, a sample with no data
  // (news of the writer's state). Read on loan: no buffer is shared between threads.
  void* samples[2] = {nullptr, nullptr};
  dds_sample_info_t info[2];
  const dds_return_t n = dds_read(latest_, samples, info, 2, 2);
  bool found = false;
  for (dds_return_t i = n - 1; i >= 0 && !found; --i)
    if (info[i].valid_data) {
      std::memcpy(message, samples[i], message_size_);
      found = true;
    }
  if (n > 0) dds_return_loan(latest_, samples, n);
  return found;
}

bool Endpoint::wait(std::chrono::nanoseconds timeout) const {
  return dds_waitset_wait(waitset_, nullptr, 0, timeout.count()) > 0;
}

ReaderHealth Endpoint::health() const {
  ReaderHealth h;
  h.alive_writers = alive_writers_.load(std::memory_order_relaxed);
  h.liveliness_lost = liveliness_lost_.load(std::memory_order_relaxed);
  h.deadlines_missed = deadlines_missed_.load(std::memory_order_relaxed);
  h.rejected = rejected_.load(std::memory_order_relaxed);
  return h;
}

std::uint32_t Endpoint::matched() const {
  if (end_ == End::writer) {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(writer_, &s) == DDS_RETCODE_OK ? s.current_count : 0;
  }
  dds_subscription_matched_status_t s{};
  return dds_get_subscription_matched_status(queue_, &s) == DDS_RETCODE_OK ? s.current_count : 0;
}

void Endpoint::on_liveliness_changed(dds_entity_t, dds_liveliness_changed_status_t status, void* self) {
  auto& e = *static_cast<Endpoint*>(self);
  e.alive_writers_.store(status.alive_count, std::memory_order_relaxed);
  // The changes since the last call: alive → not alive, or alive → gone. Not alive → gone was
  // counted when it stopped being alive.
  if (status.alive_count_change < 0)
    e.liveliness_lost_.fetch_add(static_cast<std::uint64_t>(-status.alive_count_change), std::memory_order_relaxed);
}

void Endpoint::on_deadline_missed(dds_entity_t, dds_requested_deadline_missed_status_t status, void* self) {
  static_cast<Endpoint*>(self)->deadlines_missed_.store(status.total_count, std::memory_order_relaxed);
}

}  // namespace workcell::dds
