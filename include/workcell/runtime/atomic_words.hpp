#pragma once
// A trivially copyable value kept as an array of atomic 64-bit words. Seqlock-style transports
// copy payloads that a writer may be overwriting at the same moment; doing it with plain memcpy
// is a data race (undefined behaviour, and ThreadSanitizer reports it), doing it word by word
// with atomics is not. Stores are release and loads acquire, so a reader that sees any word of a
// newer value also sees whatever the writer did before it (the odd sequence count): the seqlock
// needs no standalone fences, which ThreadSanitizer does not model. On x86 both compile to plain
// moves.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace workcell::runtime {

template <class T>
class AtomicWords {
  static_assert(std::is_trivially_copyable_v<T>, "runtime transports copy values as raw bytes");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  void store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> buffer{};
    std::memcpy(buffer.data(), &value, sizeof(T));
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buffer[i], std::memory_order_release);
  }
  // May return a mix of two stores when a writer is active: the caller's sequence check decides.
  void load(T& out) const noexcept {
    std::array<std::uint64_t, kWords> buffer;
    for (std::size_t i = 0; i < kWords; ++i) buffer[i] = words_[i].load(std::memory_order_acquire);
    // Trivially copyable (the static_assert) is all memcpy needs; void* tells GCC we know T has
    // default member initializers.
    std::memcpy(static_cast<void*>(&out), buffer.data(), sizeof(T));
  }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

// Cache line size: indices written by different threads sit on different lines.
inline constexpr std::size_t kCacheLine = 64;

}  // namespace workcell::runtime
