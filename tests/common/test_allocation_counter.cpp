// The counting allocator of vf2_test_allocation_counter: what every no-allocation test relies on.
#include <catch2/catch.hpp>

#include <cstddef>
#include <new>
#include <thread>

#include "vf2/testing/allocation_counter.hpp"

using vf2::testing::allocations_on_this_thread;
using vf2::testing::allocations_total;
using vf2::testing::count_allocations;
using vf2::testing::ProcessAllocationWindow;
using vf2::testing::ThreadAllocationWindow;

namespace {
// Explicit calls of the allocation functions: unlike a new-expression they cannot be elided.
void allocate_once_in_every_form() {
  ::operator delete(::operator new(16));
  ::operator delete[](::operator new[](16));
  ::operator delete(::operator new(16, std::nothrow), std::nothrow);
  ::operator delete[](::operator new[](16, std::nothrow), std::nothrow);
#if defined(__cpp_sized_deallocation)  // clang declares the sized forms only with -fsized-deallocation
  ::operator delete(::operator new(16), std::size_t{16});
  ::operator delete[](::operator new[](16), std::size_t{16});
#else
  ::operator delete(::operator new(16));
  ::operator delete[](::operator new[](16));
#endif
}
}  // namespace

TEST_CASE("every replaced form of operator new counts once, on the total and on this thread", "[alloc-counter]") {
  const std::uint64_t total_before = allocations_total();
  const std::uint64_t thread_before = allocations_on_this_thread();
  allocate_once_in_every_form();
  const std::uint64_t total_after = allocations_total();
  const std::uint64_t thread_after = allocations_on_this_thread();
  CHECK(total_after - total_before == 6);
  CHECK(thread_after - thread_before == 6);
}

TEST_CASE("operator new(0) returns distinct usable pointers", "[alloc-counter]") {
  void* a = ::operator new(0);
  void* b = ::operator new(0);
  const bool distinct = a != b;
  ::operator delete(a);
  ::operator delete(b);
  CHECK(distinct);
}

TEST_CASE("a window counts from its opening to close(), then stays fixed", "[alloc-counter]") {
  ProcessAllocationWindow window;
  const std::uint64_t at_start = window.count();
  ::operator delete(::operator new(8));
  const std::uint64_t while_open = window.count();
  ::operator delete(::operator new(8));
  const std::uint64_t closed = window.close();
  ::operator delete(::operator new(8));  // after close: not counted
  const std::uint64_t later = window.count();
  const std::uint64_t closed_again = window.close();
  CHECK(at_start == 0);
  CHECK(while_open == 1);
  CHECK(closed == 2);
  CHECK(later == 2);
  CHECK(closed_again == 2);
}

TEST_CASE("windows may overlap: each counts what happened while it was open", "[alloc-counter]") {
  ProcessAllocationWindow outer;
  ::operator delete(::operator new(8));
  std::uint64_t inner_count = 0;
  {
    ProcessAllocationWindow inner;
    ::operator delete(::operator new(8));
    inner_count = inner.close();
  }
  const std::uint64_t outer_count = outer.close();
  CHECK(inner_count == 1);
  CHECK(outer_count == 2);
}

TEST_CASE("the process window sees another thread's allocation, the thread window does not", "[alloc-counter]") {
  ProcessAllocationWindow process;
  ThreadAllocationWindow this_thread;
  std::uint64_t seen_by_worker_window = 0;
  std::thread worker([&] {
    ThreadAllocationWindow worker_window;
    ::operator delete(::operator new(32));
    ::operator delete[](::operator new[](32));
    seen_by_worker_window = worker_window.close();
  });
  worker.join();  // std::thread's own start-up may allocate too: only the thread window is exact
  const std::uint64_t own = this_thread.close();
  ::operator delete(::operator new(8));
  const std::uint64_t own_after_close = this_thread.count();
  const std::uint64_t everyone = process.close();
  CHECK(seen_by_worker_window == 2);
  CHECK(own_after_close == own);
  CHECK(everyone >= own + 2);
}

TEST_CASE("count_allocations counts what its callable allocates", "[alloc-counter]") {
  CHECK(count_allocations([] {}) == 0);
  CHECK(count_allocations([] { ::operator delete(::operator new(8)); }) == 1);
  CHECK(count_allocations(allocate_once_in_every_form) == 6);
}
