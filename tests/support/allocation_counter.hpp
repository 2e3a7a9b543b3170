#pragma once
// Counts heap allocations, for the tests that the periodic path never allocates. Linking
// workcell_allocation_counter replaces the global operator new and delete of the test binary.
#include <cstdint>

namespace workcell::test {

// The allocations of this thread while it lives.
class Counting {
 public:
  Counting();
  ~Counting();
  Counting(const Counting&) = delete;
  Counting& operator=(const Counting&) = delete;
  std::int64_t count() const;

 private:
  std::int64_t start_;
};

// Every allocation of every thread since the process started.
std::int64_t total_allocations();

}  // namespace workcell::test
