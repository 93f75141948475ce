// The RT-side paths allocate nothing after construction: a lockstep executor driving a task that
// logs to a LogRing, publishes through a TripleBuffer/Seqlock/SpscRing and records telemetry, for
// 20,000 ticks including overruns and full rings. Counted by replacing the global operator new.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "vf2/hal/clock.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/log_ring.hpp"
#include "vf2/rtos/seqlock.hpp"
#include "vf2/rtos/spsc_ring.hpp"
#include "vf2/rtos/telemetry.hpp"
#include "vf2/rtos/triple_buffer.hpp"

namespace {
thread_local bool t_counting = false;
std::atomic<std::uint64_t> g_allocations{0};
void* counted_malloc(std::size_t size) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_malloc(size); }
void* operator new[](std::size_t size) { return counted_malloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace vf2::rtos;
using vf2::hal::Nanoseconds;

namespace {
struct Command {
  double q[7];
  std::uint64_t seq;
};

class BusyTask final : public Task {
 public:
  BusyTask(vf2::hal::ManualClock& clock, LogRing& log, TelemetryRecorder& telemetry)
      : clock_(clock), log_(log), telemetry_(telemetry), queue_(64) {}
  void tick(Nanoseconds now) override {
    ++ticks_;
    Command c{};
    c.seq = ticks_;
    for (int j = 0; j < 7; ++j) c.q[j] = 0.001 * static_cast<double>(ticks_ + static_cast<std::uint64_t>(j));
    latest_.write(c);
    seqlock_.store(c);
    queue_.try_push(c);  // nobody pops: fills and then refuses, without allocating
    if (ticks_ % 10 == 0) log_.log(now, LogLevel::kInfo, "tick {} q1 {}", ticks_, c.q[0]);
    TelemetryRecord r;
    r.time_ns = now;
    r.tick = ticks_;
    r.q[0] = c.q[0];
    telemetry_.record(r);  // the ring is small: most are dropped and counted
    if (ticks_ % 1000 == 0) clock_.advance(3'000'000);  // an overrun now and then
  }
  std::uint64_t ticks_ = 0;

 private:
  vf2::hal::ManualClock& clock_;
  LogRing& log_;
  TelemetryRecorder& telemetry_;
  TripleBuffer<Command> latest_;
  Seqlock<Command> seqlock_;
  SpscRing<Command> queue_;
};
}  // namespace

TEST_CASE("No allocation on the RT side across 20,000 lockstep ticks", "[rtos][allocation]") {
  vf2::hal::ManualClock clock(0);
  LogRing log(256, "control");
  TelemetryRecorder telemetry(128);
  BusyTask task(clock, log, telemetry);
  LockstepRunner runner(task, clock);
  runner.run(100);  // warm-up (nothing should allocate here either, but construction is over now)
  g_allocations.store(0);
  t_counting = true;
  runner.run(20'000);
  t_counting = false;
  CHECK(g_allocations.load() == 0);
  CHECK(task.ticks_ == 20'100);
  CHECK(runner.stats().counters.overruns == 20);
  CHECK(log.dropped() > 0);
  CHECK(telemetry.dropped() > 0);
  // The counter does work: one std::string allocation is seen.
  t_counting = true;
  {
    std::string s(100, 'x');
    (void)s;
  }
  t_counting = false;
  CHECK(g_allocations.load() == 1);
}
