#pragma once
// Counts heap allocations while armed, for tests that real-time code allocates nothing. A test binary
// that links allocation_counter.cpp has its global operator new replaced by a counting one.
//
//   pipekit::test::AllocationCounter count;   // armed from here
//   kin.inverse(X, q, out);
//   EXPECT_EQ(count.stop(), 0);

namespace pipekit::test {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Disarms and returns the allocations counted since construction.
  long stop();
};

}  // namespace pipekit::test
