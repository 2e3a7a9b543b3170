#pragma once
// dds::ChannelTransport<T>: a control::Transport<T> over a DDS topic, so a control::Channel<T> can
// cross processes (Channel::use). One end per object: a writer end publishes what the channel
// writes; a reader end reads what the writer's process published. T is a payload messages.hpp
// knows (control::FeedbackSample, control::CycleStatus). Reads copy from the DDS reader's cache
// and never block; a write does not block unless the history is keep-all (qos.hpp). Cyclone
// allocates in a write and takes locks in both, so this is a transport between processes: within
// one, use the lock-free transports of runtime/.
#include <chrono>
#include <cstdint>
#include <string>

#include "workcell/control/channel.hpp"
#include "workcell/dds/endpoint.hpp"
#include "workcell/dds/messages.hpp"
#include "workcell/dds/participant.hpp"
#include "workcell/dds/qos.hpp"

namespace workcell::dds {

template <class T>
class ChannelTransport final : public control::Transport<T> {
 public:
  using Wire = typename Message<T>::Wire;

  // Both ends of a channel name the same topic with the same QoS. Throws as Endpoint does.
  ChannelTransport(const Participant& participant, const std::string& topic, const ChannelQos& qos, End end)
      : endpoint_(participant, Message<T>::type(), topic, qos, end) {}

  // Writer end; a write DDS refuses is counted (write_failures).
  void write(const control::Stamped<T>& value) override {
    const Wire message = to_message(value);
    endpoint_.write(&message);
  }
  // Reader end: the newest value received, whether or not read_next has passed it.
  bool read_latest(control::Stamped<T>& out) const override {
    Wire message;
    return endpoint_.read_latest(&message) && from_message(message, out);
  }
  // Reader end: takes the oldest value held that is newer than `after`, discarding older ones:
  // each value in order for a keep-all or keep-last-N reader that keeps up, the newest for
  // keep-last 1.
  bool read_next(control::Stamped<T>& out, std::uint64_t after) override {
    Wire message;
    while (endpoint_.take_next(&message)) {
      control::Stamped<T> value;
      if (!from_message(message, value)) {
        endpoint_.count_rejected();
      } else if (value.sequence > after) {
        out = value;
        return true;
      }
    }
    return false;
  }

  // Reader end: waits until read_next may have a value (for a reader that is not periodic).
  bool wait(std::chrono::nanoseconds timeout) const { return endpoint_.wait(timeout); }
  ReaderHealth health() const { return endpoint_.health(); }
  std::uint32_t matched() const { return endpoint_.matched(); }
  std::uint64_t write_failures() const { return endpoint_.write_failures(); }
  bool wait_for_acknowledgements(std::chrono::nanoseconds timeout) const {
    return endpoint_.wait_for_acknowledgements(timeout);
  }

 private:
  Endpoint endpoint_;
};

// A channel read in this thread and published to other threads and processes: a local slot for
// the readers here; a DDS writer end for those there, which publishes the newest value when told
// (publish()), so that the thread can first do what is more urgent (send the robot its command).
template <class T>
class PublishedSlot final : public control::Transport<T> {
 public:
  PublishedSlot(const Participant& participant, const std::string& topic, const ChannelQos& qos)
      : writer_(participant, topic, qos, End::writer) {}
  void write(const control::Stamped<T>& value) override {
    local_.write(value);
    unpublished_ = true;
  }
  bool read_latest(control::Stamped<T>& out) const override { return local_.read_latest(out); }
  bool read_next(control::Stamped<T>& out, std::uint64_t after) override { return local_.read_next(out, after); }
  // Publishes the newest value, if not yet published.
  void publish() {
    control::Stamped<T> latest;
    if (!unpublished_ || !local_.read_latest(latest)) return;
    writer_.write(latest);
    unpublished_ = false;
  }
  const ChannelTransport<T>& writer() const { return writer_; }

 private:
  control::LatestSlot<T> local_;
  ChannelTransport<T> writer_;
  bool unpublished_ = false;
};

}  // namespace workcell::dds
