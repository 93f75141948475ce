// The safety-I/O thread must not allocate after configure(): counts every operator new across
// thousands of lockstep ticks full of events (e-stop, faults, error frames, EMCY, refused resets).
// The counting operator new replaces the global one for this test executable only.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "lockstep_rig.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

void* counted_alloc_nothrow(std::size_t n) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace

// Every non-aligned form, so that no allocation escapes the count and every delete matches its new
// (the sanitizers check the pairing).
void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc_nothrow(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc_nothrow(n); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using vf2::test::kMs;

TEST_CASE("SafetyIoNode and MockSafetyNode do not allocate while running", "[safety-io][allocation]") {
  vf2::test::LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  long reset_ok = 0;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 5000; ++i) {
    switch (i % 500) {
      case 10: rig.node.press_estop(); break;
      case 40: rig.node.release_estop(); break;
      case 60: rig.node.inject_error_frame(vf2::hal::kCanErrProtocol); break;
      case 80: rig.node.inject_bus_off(); break;
      case 90: rig.node.inject_bus_restart(); break;
      case 120: rig.node.send_emergency(rig.now, vf2::hal::canopen::Emergency{0x2310, 0x03, {}}); break;
      case 150: rig.node.send_emergency(rig.now, vf2::hal::canopen::Emergency{}); break;
      case 200:
        rig.node.add_fault({vf2::mocks::FaultKind::Drop, vf2::mocks::kFrameHeartbeat, rig.now, rig.now + 50 * kMs, 0,
                            vf2::mocks::Corruption::DlcShort});
        break;
      case 300:
        rig.node.add_fault({vf2::mocks::FaultKind::Corrupt, vf2::mocks::kFrameTpdo, rig.now, rig.now + 5 * kMs, 0,
                            vf2::mocks::Corruption::DlcLong});
        break;
      case 350: rig.node.power_on(rig.now); break;
      case 400: rig.node.clear_faults(); break;
      default: break;
    }
    if (i % 500 == 450) rig.io.set_outputs({false, false});
    if (i % 500 == 455 && rig.io.reset_latch(rig.now) == vf2::hal::SafetyIoStatus::Ok) ++reset_ok;
    if (i % 500 == 460) rig.io.set_outputs({true, true});
    if (i % 7 == 0) (void)rig.io.reset_latch(rig.now);  // mostly refused: formats its reason
    rig.tick();
  }
  g_counting = false;
  CHECK(g_allocations.load() == 0);
  CHECK(reset_ok == 10);  // every cycle ended healthy and could be reset: the events really happened
  CHECK(rig.io.counters().stops_latched >= 10);
}
