#pragma once
// Tasks exchange data through channels: one writer publishes values stamped with their time and a
// sequence number; readers get copies (never a pointer into the channel's storage) and can tell a
// new value by its sequence. Where a channel keeps its values is its transport, a policy chosen by
// whatever wires the tasks: the simulator's single-thread slot by default, lock-free transports
// across threads in the real-time runtime (runtime/), with task code unchanged.
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

namespace workcell::control {

template <class T>
struct Stamped {
  T value{};
  double time = 0.0;           // s, when it was published
  std::uint64_t sequence = 0;  // 1 for the first value
};

// One writer; a transport says whether it supports several readers.
template <class T>
class Transport {
 public:
  virtual ~Transport() = default;
  virtual void write(const Stamped<T>& value) = 0;
  // The newest value written; false when none was.
  virtual bool read_latest(Stamped<T>& out) const = 0;
  // The next value after sequence `after` that this transport still holds: the newest one for a
  // latest-value transport, the oldest unread one for a queue. False when there is none.
  virtual bool read_next(Stamped<T>& out, std::uint64_t after) = 0;
};

// The simulator's transport: one slot, one thread.
template <class T>
class LatestSlot final : public Transport<T> {
 public:
  void write(const Stamped<T>& value) override { slot_ = value; }
  bool read_latest(Stamped<T>& out) const override {
    if (slot_.sequence == 0) return false;
    out = slot_;
    return true;
  }
  bool read_next(Stamped<T>& out, std::uint64_t after) override {
    if (slot_.sequence <= after) return false;
    out = slot_;
    return true;
  }

 private:
  Stamped<T> slot_;
};

template <class T>
class Channel {
 public:
  Channel() : transport_(std::make_unique<LatestSlot<T>>()) {}
  // Replaces the transport; only before the first value is published.
  void use(std::unique_ptr<Transport<T>> transport) { transport_ = std::move(transport); }

  void publish(const T& value, double time) { transport_->write(Stamped<T>{value, time, ++sequence_}); }
  std::optional<Stamped<T>> latest() const {
    Stamped<T> out;
    if (!transport_->read_latest(out)) return std::nullopt;
    return out;
  }
  bool next(Stamped<T>& out, std::uint64_t after) const { return transport_->read_next(out, after); }

 private:
  std::unique_ptr<Transport<T>> transport_;
  std::uint64_t sequence_ = 0;
};

// The end of a channel a task reads; remembers which value it saw last.
template <class T>
class Reader {
 public:
  explicit Reader(const Channel<T>& channel) : channel_(&channel) {}
  std::optional<Stamped<T>> latest() const { return channel_->latest(); }
  // The next value published since the last call (for a latest-value transport: the newest), else
  // nullopt.
  std::optional<Stamped<T>> fresh() {
    Stamped<T> out;
    if (!channel_->next(out, seen_)) return std::nullopt;
    seen_ = out.sequence;
    return out;
  }

 private:
  const Channel<T>* channel_;
  std::uint64_t seen_ = 0;
};

}  // namespace workcell::control
