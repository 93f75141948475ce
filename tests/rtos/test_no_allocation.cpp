// The RT-side paths allocate nothing after construction: a lockstep executor driving a task that
// logs to a LogRing, publishes through a TripleBuffer/Seqlock/SpscRing and records telemetry, for
// 20,000 ticks including overruns and full rings. Counted by the executable's replaced global
// operator new, on this thread only (vf2/testing/allocation_counter.hpp).
#include <catch2/catch.hpp>

#include <string>

#include "vf2/hal/clock.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/log_ring.hpp"
#include "vf2/rtos/seqlock.hpp"
#include "vf2/rtos/spsc_ring.hpp"
#include "vf2/rtos/telemetry.hpp"
#include "vf2/rtos/triple_buffer.hpp"
#include "vf2/testing/allocation_counter.hpp"

using namespace vf2::rtos;
using vf2::testing::ThreadAllocationWindow;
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
  ThreadAllocationWindow window;
  runner.run(20'000);
  const std::uint64_t allocations = window.close();
  CHECK(allocations == 0);
  CHECK(task.ticks_ == 20'100);
  CHECK(runner.stats().counters.overruns == 20);
  CHECK(log.dropped() > 0);
  CHECK(telemetry.dropped() > 0);
  // The counter does work: one std::string allocation is seen.
  ThreadAllocationWindow self_check;
  {
    std::string s(100, 'x');
    (void)s;
  }
  CHECK(self_check.close() == 1);
}
