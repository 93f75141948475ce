// The replaced global allocation functions of every test executable that links
// vf2_test_allocation_counter (see vf2/testing/allocation_counter.hpp). malloc/free underneath, so a
// sanitizer still pairs every allocation with its release; each new counts before it allocates.
#include "vf2/testing/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::uint64_t> g_allocations{0};
// Trivial and constant-initialised: usable from operator new on any thread, also during thread start-up.
thread_local std::uint64_t t_allocations = 0;

void* counted_malloc(std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++t_allocations;
  return std::malloc(n == 0 ? 1 : n);  // operator new(0) must still return a unique pointer
}

void* counted_malloc_or_throw(std::size_t n) {
  if (void* p = counted_malloc(n)) return p;
  throw std::bad_alloc();
}
}  // namespace

namespace vf2::testing {
std::uint64_t allocations_total() noexcept { return g_allocations.load(std::memory_order_relaxed); }
std::uint64_t allocations_on_this_thread() noexcept { return t_allocations; }
}  // namespace vf2::testing

void* operator new(std::size_t n) { return counted_malloc_or_throw(n); }
void* operator new[](std::size_t n) { return counted_malloc_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
