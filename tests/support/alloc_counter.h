// Counts heap allocations made through operator new in the current thread, for tests that prove a
// hot path allocates nothing (in the spirit of Drake's limit_malloc.h). Link
// hybridgait_test_alloc_counter into the test program: it replaces the global operator new/delete.
//
//   hybridgait::testing::AllocationCounter counter;   // starts counting
//   ... code under test ...
//   EXPECT_EQ(counter.count(), 0);
//
// Under AddressSanitizer the sanitizer owns operator new; the counter then reports
// AllocationCounter::kUnavailable and tests should skip (GTEST_SKIP) - see Available().
#pragma once

#include <cstdint>

namespace hybridgait::testing {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  // Allocations made by this thread since construction (or the last Reset()).
  std::int64_t count() const;
  void Reset();
  // False when the replacement operator new is not in effect (sanitizer builds).
  static bool Available();

 private:
  std::int64_t start_;
};

}  // namespace hybridgait::testing
