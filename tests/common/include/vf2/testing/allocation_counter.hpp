#pragma once
// Counting heap allocations in a test executable. Link the OBJECT library `vf2_test_allocation_counter`
// (tests/common/CMakeLists.txt) and the executable's global operator new / new[] (plain and nothrow)
// and operator delete / delete[] (plain, sized, nothrow) are replaced by malloc/free-based versions
// that count every allocation, on every thread, always. The windows below read those counters:
//
//   vf2::testing::ProcessAllocationWindow window;   // counts from here on, every thread
//   run_the_hot_path();
//   const std::uint64_t n = window.close();          // close before CHECK: Catch may allocate itself
//   CHECK(n == 0);
//
// Aligned (std::align_val_t) forms are not replaced: nothing under test uses over-aligned types on the
// heap, and those calls stay paired with the toolchain's own delete. Because every other form goes to
// malloc/free, ASan/TSan still see each allocation paired with its release.
#include <cstdint>
#include <utility>

namespace vf2::testing {

// Allocations through operator new/new[] since the program started, summed over every thread.
[[nodiscard]] std::uint64_t allocations_total() noexcept;
// The same, only those made by the calling thread.
[[nodiscard]] std::uint64_t allocations_on_this_thread() noexcept;

// Counts the allocations `Counter` sees from construction until close(). Windows may overlap: each
// is only a start (and end) reading of the running counter.
template <std::uint64_t (*Counter)() noexcept>
class AllocationWindow {
 public:
  AllocationWindow() noexcept : start_(Counter()) {}
  AllocationWindow(const AllocationWindow&) = delete;
  AllocationWindow& operator=(const AllocationWindow&) = delete;

  // Stops counting and returns the count; later calls return the same number.
  std::uint64_t close() noexcept {
    if (open_) {
      end_ = Counter();
      open_ = false;
    }
    return end_ - start_;
  }
  // Allocations so far while open, the final count once closed.
  [[nodiscard]] std::uint64_t count() const noexcept { return (open_ ? Counter() : end_) - start_; }

 private:
  std::uint64_t start_;
  std::uint64_t end_ = 0;
  bool open_ = true;
};

// Every thread's allocations: for code that may allocate on a thread it starts or a pool it uses.
using ProcessAllocationWindow = AllocationWindow<&allocations_total>;
// Only the calling thread's: another thread of the test may allocate meanwhile. Read it (count(),
// close()) on the thread that opened it.
using ThreadAllocationWindow = AllocationWindow<&allocations_on_this_thread>;

// The allocations (every thread) made while `f()` runs.
template <typename F>
std::uint64_t count_allocations(F&& f) {
  ProcessAllocationWindow window;
  std::forward<F>(f)();
  return window.close();
}

}  // namespace vf2::testing
