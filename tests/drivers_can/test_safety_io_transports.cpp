// The same fail-safe scenarios on both test transports — the in-memory bus and a real socketpair
// carrying struct can_frame bytes — stepped on simulated time, so the socket backend's filters,
// error mask and bus-off emulation are exercised with the exact expectations of the lockstep bus.
#include <catch2/catch.hpp>

#include "lockstep_rig.hpp"

using namespace vf2;
using vf2::test::kMs;
namespace co = vf2::hal::canopen;
using hal::Nanoseconds;
using hal::SafetyIoStatus;

TEMPLATE_TEST_CASE("Transport: start-up and outputs", "[safety-io][transport]", vf2::test::MemoryTransport,
                   vf2::test::SocketpairTransport) {
  vf2::test::BasicRig<TestType> rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  rig.run_for(5 * kMs);
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{true, true});
  CHECK(rig.last_poll == SafetyIoStatus::Ok);
}

TEMPLATE_TEST_CASE("Transport: heartbeat loss within timeout + one period", "[safety-io][transport][heartbeat]",
                   vf2::test::MemoryTransport, vf2::test::SocketpairTransport) {
  vf2::test::BasicRig<TestType> rig;
  rig.bring_up();
  rig.run_for(3 * kMs);
  const Nanoseconds start = rig.now;
  const Nanoseconds last = rig.node.last_heartbeat_sent();
  rig.node.add_fault({mocks::FaultKind::Drop, mocks::kFrameHeartbeat, start, start + 500 * kMs, 0,
                      mocks::Corruption::DlcShort});
  REQUIRE(rig.run_until([&] { return rig.has(hal::kCauseNoHeartbeat); }, 200 * kMs));
  const Nanoseconds at = rig.now - rig.tick_length;
  CHECK(at - start <= 40 * kMs);
  CHECK(at - last == 31 * kMs);
  CHECK(rig.in().estop);
}

TEMPLATE_TEST_CASE("Transport: e-stop press latches a category 1 stop", "[safety-io][transport][estop]",
                   vf2::test::MemoryTransport, vf2::test::SocketpairTransport) {
  vf2::test::BasicRig<TestType> rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  rig.run_for(5 * kMs);
  rig.node.press_estop();
  rig.tick();
  CHECK(rig.has(hal::kCauseEstopPressed));
  CHECK(rig.io.commanded_outputs() == co::DigitalOutputs{true, false});
  rig.run_for((rig.cfg.category1_stop_ms + 10) * kMs);
  CHECK(rig.io.commanded_outputs() == co::DigitalOutputs{false, false});
  CHECK(rig.in().stop_latched);
}

TEMPLATE_TEST_CASE("Transport: error frame and bus-off read as e-stop", "[safety-io][transport][bus-off]",
                   vf2::test::MemoryTransport, vf2::test::SocketpairTransport) {
  vf2::test::BasicRig<TestType> rig;
  rig.bring_up();
  rig.node.inject_error_frame(hal::kCanErrNoAck);
  rig.tick();
  CHECK(rig.has(hal::kCauseErrorFrame));
  CHECK(rig.in().estop);
  rig.run_for(5 * kMs);
  REQUIRE(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  rig.node.inject_bus_off();
  rig.tick();
  CHECK(rig.has(hal::kCauseBusOff));
  CHECK(rig.in().bus_state == hal::CanBusState::BusOff);
  rig.run_for(40 * kMs);
  CHECK(rig.has(hal::kCauseNoHeartbeat));  // frames are lost while bus-off
  CHECK(rig.transport.controller_end().stats().rx_lost_bus_off > 0);
  rig.node.inject_bus_restart();
  rig.run_for(30 * kMs);
  CHECK(rig.in().causes == 0);
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
}

TEMPLATE_TEST_CASE("Transport: EMCY reported, malformed TPDO latches", "[safety-io][transport][emcy]",
                   vf2::test::MemoryTransport, vf2::test::SocketpairTransport) {
  vf2::test::BasicRig<TestType> rig;
  rig.bring_up();
  rig.node.send_emergency(rig.now, co::Emergency{0x3210, co::kErrRegVoltage | co::kErrRegGeneric, {9, 8, 7, 6, 5}});
  rig.tick();
  REQUIRE(rig.in().has_emcy);
  CHECK(rig.in().last_emcy.error_code == 0x3210);
  CHECK(rig.in().last_emcy.manufacturer == std::array<std::uint8_t, 5>{9, 8, 7, 6, 5});
  CHECK(rig.has(hal::kCauseEmergency));
  rig.node.send_emergency(rig.now, co::Emergency{});
  rig.run_for(5 * kMs);
  REQUIRE(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  rig.node.add_fault({mocks::FaultKind::Corrupt, mocks::kFrameTpdo, rig.now, rig.now + 15 * kMs, 0,
                      mocks::Corruption::ReservedBits});
  rig.run_for(20 * kMs);
  CHECK((rig.in().latched_causes & hal::kCauseMalformedFrame) != 0);
  CHECK(rig.in().stop_latched);
}
