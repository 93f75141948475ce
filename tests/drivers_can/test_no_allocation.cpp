// The safety-I/O thread must not allocate after configure(): counts every operator new across
// thousands of lockstep ticks full of events (e-stop, faults, error frames, EMCY, refused resets).
// Counted by this executable's replaced global operator new (vf2/testing/allocation_counter.hpp).
#include <catch2/catch.hpp>

#include "lockstep_rig.hpp"
#include "vf2/testing/allocation_counter.hpp"

using vf2::test::kMs;

TEST_CASE("SafetyIoNode and MockSafetyNode do not allocate while running", "[safety-io][allocation]") {
  vf2::test::LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  long reset_ok = 0;
  vf2::testing::ProcessAllocationWindow window;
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
  const std::uint64_t allocations = window.close();
  CHECK(allocations == 0);
  CHECK(reset_ok == 10);  // every cycle ended healthy and could be reset: the events really happened
  CHECK(rig.io.counters().stops_latched >= 10);
}
