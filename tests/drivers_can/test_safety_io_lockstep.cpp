// SafetyIoNode against MockSafetyNode on the in-memory lockstep bus: start-up, heartbeat loss,
// stale inputs, e-stop, error frames, bus-off, EMCY, malformed frames, node reboot, controller
// death, the category 1 stop and its latch. Simulated time, 1 ms ticks: no timing asserts, only
// what happens at which simulated instant.
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "lockstep_rig.hpp"

using namespace vf2;
using vf2::test::kMs;
using vf2::test::LockstepRig;
namespace co = vf2::hal::canopen;
using hal::Nanoseconds;
using hal::SafetyIoStatus;

TEST_CASE("Before activation and before the node speaks, everything reads as e-stop", "[safety-io]") {
  mocks::MemoryCanBus bus;
  config::SafetyIoConfig cfg;
  drivers::estop_can::SafetyIoNode io(bus.endpoint(0), cfg);
  CHECK(io.inputs().estop);
  CHECK(io.inputs().stop_latched);
  CHECK_FALSE(io.inputs().estop_chain_healthy);
  CHECK(io.activate(0) == SafetyIoStatus::NotConfigured);
  CHECK(io.poll(0) == SafetyIoStatus::NotActive);
  REQUIRE(io.configure() == SafetyIoStatus::Ok);
  REQUIRE(io.activate(0) == SafetyIoStatus::Ok);
  REQUIRE(io.poll(kMs) == SafetyIoStatus::Ok);
  const auto& in = io.inputs();
  CHECK(in.estop);
  CHECK((in.causes & hal::kCauseNoHeartbeat) != 0);
  CHECK((in.causes & hal::kCauseNoInputs) != 0);
  CHECK((in.causes & hal::kCauseNodeNotOperational) != 0);
  CHECK_FALSE(in.node_heartbeat_healthy);
  CHECK(in.inputs_stale);
  CHECK(io.reset_latch(kMs) == SafetyIoStatus::ResetRefused);
  CHECK(std::string(io.last_error()).find("no node heartbeat") != std::string::npos);
}

TEST_CASE("A configuration the driver cannot run is refused with the reason", "[safety-io]") {
  mocks::MemoryCanBus bus;
  config::SafetyIoConfig cfg;
  cfg.node_id = 0;
  drivers::estop_can::SafetyIoNode bad_id(bus.endpoint(0), cfg);
  CHECK(bad_id.configure() == SafetyIoStatus::InvalidConfig);
  CHECK(std::string(bad_id.last_error()).find("node_id must be 1..127") != std::string::npos);
  cfg = {};
  cfg.node_heartbeat_timeout_ms = 10;  // == period
  drivers::estop_can::SafetyIoNode bad_timeout(bus.endpoint(0), cfg);
  CHECK(bad_timeout.configure() == SafetyIoStatus::InvalidConfig);
  CHECK(std::string(bad_timeout.last_error()).find("node_heartbeat_timeout_ms") != std::string::npos);
}

TEST_CASE("Start-up: NMT start puts the node in operational, power-up stays latched until reset",
          "[safety-io][nmt]") {
  LockstepRig rig;
  CHECK(rig.node.counters().boot_ups_sent == 1);
  rig.run_for(50 * kMs);
  CHECK(rig.node.nmt_state() == co::NmtState::Operational);
  CHECK(rig.node.counters().nmt_received >= 1);
  CHECK(rig.io.counters().nmt_starts_sent >= 1);
  const auto& in = rig.in();
  CHECK(in.causes == 0);
  CHECK(in.node_heartbeat_healthy);
  CHECK(in.estop_chain_healthy);
  CHECK_FALSE(in.inputs_stale);
  CHECK(in.node_state == co::NmtState::Operational);
  CHECK(in.stop_latched);  // power-up is a stop
  CHECK(in.estop);
  CHECK((in.latched_causes & hal::kCauseNotActive) != 0);
  REQUIRE(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  CHECK_FALSE(rig.in().estop);
  CHECK(rig.in().latched_causes == 0);
  // The node heard the controller's heartbeat (0x701) and keeps producing its own.
  CHECK(rig.node.controller_heartbeat_alive());
  CHECK(rig.node.counters().controller_heartbeats_received >= 4);
  CHECK(rig.io.counters().heartbeats_received >= 4);
  CHECK(rig.io.counters().tpdos_received >= 4);
}

TEST_CASE("Outputs reach the node's relays only while nothing is wrong", "[safety-io][pdo]") {
  LockstepRig rig;
  rig.run_for(50 * kMs);
  // Requested while latched: forced off.
  rig.io.set_outputs({true, true});
  rig.run_for(20 * kMs);
  CHECK(rig.io.commanded_outputs() == co::DigitalOutputs{false, false});
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{false, false});
  // Reset refused while outputs are requested (a reset never restarts the machine by itself).
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::ResetRefused);
  CHECK(std::string(rig.io.last_error()).find("outputs are still requested") != std::string::npos);
  rig.io.set_outputs({false, false});
  REQUIRE(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  rig.io.set_outputs({true, false});
  rig.run_for(5 * kMs);
  CHECK(rig.node.requested_outputs() == co::DigitalOutputs{true, false});
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{true, false});
  rig.io.set_outputs({true, true});
  rig.run_for(5 * kMs);
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{true, true});
  // RPDO1 is resent periodically even without a change: about one per 10 ms.
  const auto before = rig.node.counters().rpdos_received;
  rig.run_for(100 * kMs);
  CHECK(rig.node.counters().rpdos_received - before == 10);
}

TEST_CASE("Enable switch is read from TPDO1 bit 1", "[safety-io][pdo]") {
  LockstepRig rig;
  rig.bring_up();
  CHECK_FALSE(rig.in().enable_switch);
  rig.node.set_enable_switch(true);
  rig.run_for(2 * kMs);  // TPDO1 on change: seen within the tick
  CHECK(rig.in().enable_switch);
  CHECK_FALSE(rig.in().estop);
  rig.node.set_enable_switch(false);
  rig.run_for(2 * kMs);
  CHECK_FALSE(rig.in().enable_switch);
}

TEST_CASE("Heartbeat loss is detected within consumer timeout + one producer period", "[safety-io][heartbeat]") {
  // Dropout starting at every phase of the 10 ms heartbeat period.
  for (Nanoseconds phase = 0; phase < 10 * kMs; phase += kMs) {
    LockstepRig rig;
    rig.bring_up();
    rig.run_for(phase);
    const Nanoseconds dropout_start = rig.now;
    const Nanoseconds last_heartbeat = rig.node.last_heartbeat_sent();
    REQUIRE(last_heartbeat >= 0);
    rig.node.add_fault({mocks::FaultKind::Drop, mocks::kFrameHeartbeat, dropout_start, dropout_start + 1000 * kMs, 0,
                        mocks::Corruption::DlcShort});
    const bool detected = rig.run_until([&] { return rig.has(hal::kCauseNoHeartbeat); }, 200 * kMs);
    REQUIRE(detected);
    const Nanoseconds detected_at = rig.now - rig.tick_length;  // the poll that saw it
    INFO("phase " << phase / kMs << " ms, last heartbeat " << last_heartbeat / kMs << " ms, detected "
                  << detected_at / kMs << " ms");
    CHECK(detected_at - dropout_start <= (30 + 10) * kMs);
    CHECK(detected_at - last_heartbeat > 30 * kMs);  // never before the timeout has really passed
    CHECK(detected_at - last_heartbeat <= 31 * kMs);  // and at the first poll after it
    CHECK(rig.in().estop);
    CHECK(rig.in().stop_latched);
    CHECK_FALSE(rig.in().node_heartbeat_healthy);
    CHECK((rig.in().latched_causes & hal::kCauseNoHeartbeat) != 0);
  }
}

TEST_CASE("Heartbeats back after a dropout: the stop stays latched until reset", "[safety-io][heartbeat]") {
  LockstepRig rig;
  rig.bring_up();
  mocks::ScriptStep dropout;
  dropout.at = rig.now + 10 * kMs;
  dropout.action = mocks::ScriptAction::HeartbeatDropout;
  dropout.duration = 60 * kMs;
  REQUIRE(rig.node.load_script(std::span<const mocks::ScriptStep>(&dropout, 1)));
  rig.run_for(150 * kMs);
  CHECK(rig.node.counters().frames_dropped >= 5);
  CHECK_FALSE(rig.has(hal::kCauseNoHeartbeat));  // healthy again now
  CHECK(rig.in().stop_latched);
  CHECK(rig.in().estop);
  CHECK((rig.in().latched_causes & hal::kCauseNoHeartbeat) != 0);
  REQUIRE(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  CHECK_FALSE(rig.in().estop);
}

TEST_CASE("Stale TPDO1 (dropped while heartbeats go on) reads as e-stop", "[safety-io][stale]") {
  LockstepRig rig;
  rig.bring_up();
  const Nanoseconds start = rig.now;
  const Nanoseconds last_tpdo = rig.node.last_tpdo_sent();
  rig.node.add_fault({mocks::FaultKind::Drop, mocks::kFrameTpdo, start, start + 1000 * kMs, 0,
                      mocks::Corruption::DlcShort});
  REQUIRE(rig.run_until([&] { return rig.has(hal::kCauseInputsStale); }, 200 * kMs));
  const Nanoseconds detected_at = rig.now - rig.tick_length;
  CHECK(detected_at - last_tpdo > 30 * kMs);
  CHECK(detected_at - start <= (30 + 10) * kMs);  // stale timeout + event timer
  const auto& in = rig.in();
  CHECK(in.estop);
  CHECK(in.inputs_stale);
  CHECK_FALSE(in.estop_chain_healthy);  // the last value was healthy; stale means unknown → not healthy
  CHECK_FALSE(in.enable_switch);
  CHECK(in.node_heartbeat_healthy);  // the node itself is alive
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::ResetRefused);
}

TEST_CASE("Delayed TPDO1: the gap longer than the stale timeout latches the stop", "[safety-io][stale][faults]") {
  LockstepRig rig;
  rig.bring_up();
  rig.node.add_fault({mocks::FaultKind::Delay, mocks::kFrameTpdo, rig.now, rig.now + 200 * kMs, 50 * kMs,
                      mocks::Corruption::DlcShort});
  REQUIRE(rig.run_until([&] { return rig.has(hal::kCauseInputsStale); }, 100 * kMs));
  rig.run_for(300 * kMs);
  CHECK(rig.node.counters().frames_delayed >= 15);
  CHECK_FALSE(rig.has(hal::kCauseInputsStale));  // flowing again (late, but regularly)
  CHECK(rig.in().stop_latched);
  CHECK((rig.in().latched_causes & hal::kCauseInputsStale) != 0);
}

TEST_CASE("E-stop press: category 1 stop — blast valve off at once, drive enable off by the stop time",
          "[safety-io][estop][category1]") {
  LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  rig.run_for(20 * kMs);
  REQUIRE(rig.node.relay_outputs() == co::DigitalOutputs{true, true});

  rig.node.press_estop();
  rig.tick();  // TPDO1 on change → seen in this very tick
  const Nanoseconds pressed_at = rig.now - rig.tick_length;
  CHECK(rig.has(hal::kCauseEstopPressed));
  CHECK(rig.in().estop);
  CHECK(rig.in().stop_latched);
  CHECK_FALSE(rig.in().estop_chain_healthy);
  CHECK(rig.io.latched_at() == pressed_at);
  CHECK(rig.io.counters().stops_latched == 1);
  // Same poll: blast valve commanded off, drive kept for the controlled stop.
  CHECK(rig.io.commanded_outputs() == co::DigitalOutputs{true, false});
  // The node's own relays drop at once (its hardwired chain is open).
  rig.tick();
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{false, false});

  // Drive enable drops at the latest category1_stop_ms (1200) after the latch even if still asked.
  REQUIRE(rig.cfg.category1_stop_ms == 1200);
  rig.run_for(pressed_at + 1199 * kMs - rig.now);
  CHECK(rig.io.commanded_outputs().drive_enable);
  rig.run_for(2 * kMs);
  CHECK_FALSE(rig.io.commanded_outputs().drive_enable);
  // Once dropped it stays off, even after release, until a reset.
  rig.node.release_estop();
  rig.run_for(20 * kMs);
  CHECK_FALSE(rig.has(hal::kCauseEstopPressed));
  CHECK(rig.in().estop_chain_healthy);
  CHECK(rig.io.commanded_outputs() == co::DigitalOutputs{false, false});
  CHECK(rig.in().estop);
  rig.io.set_outputs({false, false});
  REQUIRE(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  rig.io.set_outputs({true, true});
  rig.run_for(5 * kMs);
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{true, true});
}

TEST_CASE("Category 1 stop: the runtime may drop drive enable earlier, never re-enable it", "[safety-io][category1]") {
  LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  rig.run_for(10 * kMs);
  rig.node.press_estop();
  rig.run_for(100 * kMs);
  CHECK(rig.io.commanded_outputs().drive_enable);
  rig.io.set_outputs({false, false});  // the robot has stopped: the runtime drops power
  rig.tick();
  CHECK_FALSE(rig.io.commanded_outputs().drive_enable);
  rig.io.set_outputs({true, true});  // asking again during the latch does nothing
  rig.run_for(10 * kMs);
  CHECK(rig.io.commanded_outputs() == co::DigitalOutputs{false, false});
}

TEST_CASE("Reset is refused while the e-stop is still pressed", "[safety-io][estop]") {
  LockstepRig rig;
  rig.bring_up();
  rig.node.press_estop();
  rig.run_for(5 * kMs);
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::ResetRefused);
  CHECK(std::string(rig.io.last_error()).find("e-stop pressed") != std::string::npos);
  rig.node.release_estop();
  rig.run_for(5 * kMs);
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
}

TEST_CASE("An error frame reads as e-stop and latches", "[safety-io][error-frame]") {
  LockstepRig rig;
  rig.bring_up();
  rig.node.inject_error_frame(hal::kCanErrProtocol | hal::kCanErrBusError);
  rig.tick();
  CHECK(rig.has(hal::kCauseErrorFrame));
  CHECK(rig.in().estop);
  CHECK(rig.in().stop_latched);
  CHECK(rig.in().bus_fault);
  CHECK(rig.io.counters().error_frames == 1);
  CHECK(std::string(rig.io.last_error()).find("protocol violation") != std::string::npos);
  rig.tick();
  CHECK_FALSE(rig.has(hal::kCauseErrorFrame));  // a one-shot cause ...
  CHECK(rig.in().bus_fault);                    // ... kept in the latch until reset
  REQUIRE(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  CHECK_FALSE(rig.in().bus_fault);
}

TEST_CASE("Lost-arbitration reports are not subscribed (normal bus behaviour)", "[safety-io][error-frame]") {
  LockstepRig rig;
  rig.bring_up();
  rig.node.inject_error_frame(hal::kCanErrLostArbitration);
  rig.run_for(3 * kMs);
  CHECK_FALSE(rig.in().estop);
  CHECK(rig.io.counters().error_frames == 0);
}

TEST_CASE("Bus-off reads as e-stop until the controller restarts and the operator resets", "[safety-io][bus-off]") {
  LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  rig.run_for(10 * kMs);
  rig.node.inject_bus_off();
  rig.tick();
  CHECK(rig.has(hal::kCauseBusOff));
  CHECK(rig.in().bus_state == hal::CanBusState::BusOff);
  CHECK(rig.in().bus_fault);
  CHECK(rig.in().estop);
  CHECK(rig.io.commanded_outputs().blast_valve_enable == false);
  // Bus-off: nothing gets through either way; the node loses our heartbeat and drops its relays.
  rig.run_for(60 * kMs);
  CHECK(rig.io.counters().send_failures > 0);
  CHECK(rig.has(hal::kCauseNoHeartbeat));
  CHECK_FALSE(rig.node.controller_heartbeat_alive());
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{false, false});
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::ResetRefused);
  // The controller restarts (restart-ms): frames flow again, the causes clear, the latch stays.
  rig.node.inject_bus_restart();
  rig.run_for(50 * kMs);
  CHECK(rig.in().bus_state == hal::CanBusState::ErrorActive);
  CHECK_FALSE(rig.has(hal::kCauseBusOff));
  CHECK_FALSE(rig.has(hal::kCauseNoHeartbeat));
  CHECK(rig.in().stop_latched);
  CHECK(rig.node.controller_heartbeat_alive());
  rig.io.set_outputs({false, false});
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
}

TEST_CASE("EMCY frames are decoded, reported and hold the stop until the node resets them", "[safety-io][emcy]") {
  LockstepRig rig;
  rig.bring_up();
  co::Emergency e;
  e.error_code = 0x4210;
  e.error_register = co::kErrRegGeneric | co::kErrRegTemperature;
  e.manufacturer = {0x11, 0x22, 0x33, 0x44, 0x55};
  rig.node.send_emergency(rig.now, e);
  rig.tick();
  const auto& in = rig.in();
  REQUIRE(in.has_emcy);
  CHECK(in.last_emcy == e);
  CHECK(in.emcy_count == 1);
  CHECK(in.last_emcy_stamp == rig.now - rig.tick_length);
  CHECK(rig.has(hal::kCauseEmergency));
  CHECK(in.estop);
  CHECK(std::string(rig.io.last_error()).find("0x4210 (device temperature)") != std::string::npos);
  rig.run_for(20 * kMs);
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::ResetRefused);
  rig.node.send_emergency(rig.now, co::Emergency{});  // 0x0000: error reset
  rig.tick();
  CHECK(rig.in().last_emcy.is_reset());
  CHECK(rig.in().emcy_count == 2);
  CHECK_FALSE(rig.has(hal::kCauseEmergency));
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
}

TEST_CASE("Malformed frames from the node (wrong DLC, reserved bits, RTR, wrong id) latch the stop",
          "[safety-io][malformed][faults]") {
  struct Case { mocks::Corruption corruption; std::uint8_t frames; bool expect_malformed; };
  const Case cases[] = {
      {mocks::Corruption::DlcShort, mocks::kFrameTpdo, true},
      {mocks::Corruption::DlcLong, mocks::kFrameTpdo, true},
      {mocks::Corruption::ReservedBits, mocks::kFrameTpdo, true},
      {mocks::Corruption::RemoteFlag, mocks::kFrameTpdo, true},
      {mocks::Corruption::DlcLong, mocks::kFrameHeartbeat, true},
      {mocks::Corruption::ReservedBits, mocks::kFrameHeartbeat, true},  // toggle bit in a heartbeat
      // Another node's COB-ID is filtered out: not malformed, but our TPDO1 then goes stale.
      {mocks::Corruption::WrongNode, mocks::kFrameTpdo, false},
  };
  for (const Case& c : cases) {
    LockstepRig rig;
    rig.bring_up();
    rig.node.add_fault({mocks::FaultKind::Corrupt, c.frames, rig.now, rig.now + 100 * kMs, 0, c.corruption});
    rig.run_for(60 * kMs);
    INFO("corruption " << static_cast<int>(c.corruption) << " on frames " << static_cast<int>(c.frames));
    CHECK(rig.node.counters().frames_corrupted >= 1);
    CHECK(rig.in().estop);
    CHECK(rig.in().stop_latched);
    if (c.expect_malformed) {
      CHECK((rig.in().latched_causes & hal::kCauseMalformedFrame) != 0);
      CHECK(rig.io.counters().malformed_frames >= 1);
      CHECK(std::string(rig.io.last_error()).find("rejected frame") != std::string::npos);
    } else {
      CHECK(rig.io.counters().malformed_frames == 0);
      CHECK((rig.in().latched_causes & hal::kCauseInputsStale) != 0);
    }
    rig.run_for(100 * kMs);  // corruption over
    CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
  }
}

TEST_CASE("Node reboot: boot-up heartbeat, NMT start again, stop latched", "[safety-io][nmt]") {
  LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, false});
  rig.run_for(10 * kMs);
  const auto boot_ups = rig.io.counters().node_boot_ups;  // the first boot-up at rig start
  rig.node.power_on(rig.now);  // power cycle: boot-up, pre-operational, relays off
  rig.tick();
  CHECK(rig.io.counters().node_boot_ups == boot_ups + 1);
  CHECK(rig.has(hal::kCauseNodeNotOperational));
  CHECK(rig.in().estop);
  rig.run_for(20 * kMs);
  CHECK(rig.node.nmt_state() == co::NmtState::Operational);
  CHECK_FALSE(rig.has(hal::kCauseNodeNotOperational));
  CHECK(rig.in().stop_latched);
  // The node came back with its relays off; a latched stop never re-asserts drive enable.
  CHECK_FALSE(rig.io.commanded_outputs().drive_enable);
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{false, false});
}

TEST_CASE("NMT start is retried while the node does not answer", "[safety-io][nmt]") {
  LockstepRig rig;
  rig.node.disconnect();  // cable pulled from the start: the first NMT start is lost
  rig.run_for(250 * kMs);
  CHECK(rig.io.counters().nmt_starts_sent >= 3);  // t = 0, 100, 200 ms
  CHECK(rig.node.nmt_state() == co::NmtState::PreOperational);
  rig.node.reconnect(rig.now, false);
  rig.run_for(120 * kMs);
  CHECK(rig.node.nmt_state() == co::NmtState::Operational);
  CHECK(rig.in().causes == 0);
}

TEST_CASE("Disconnect and reconnect of the node", "[safety-io][faults]") {
  LockstepRig rig;
  rig.bring_up();
  rig.node.disconnect();
  REQUIRE(rig.run_until([&] { return rig.has(hal::kCauseNoHeartbeat); }, 100 * kMs));
  CHECK(rig.has(hal::kCauseInputsStale));
  rig.node.reconnect(rig.now, true);  // and it rebooted meanwhile
  rig.run_for(50 * kMs);
  CHECK(rig.node.nmt_state() == co::NmtState::Operational);
  CHECK(rig.in().causes == 0);
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
}

TEST_CASE("Controller death: the node drops its relays on heartbeat loss and sends EMCY 0x8130",
          "[safety-io][heartbeat][mock]") {
  LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  rig.run_for(10 * kMs);
  REQUIRE(rig.node.relay_outputs() == co::DigitalOutputs{true, true});
  const auto emcys = rig.node.counters().emcys_sent;
  // The controller stops polling: only the node steps.
  for (int i = 0; i < 40; ++i) {
    rig.node.step(rig.now);
    rig.now += kMs;
  }
  CHECK_FALSE(rig.node.controller_heartbeat_alive());
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{false, false});
  CHECK(rig.node.counters().emcys_sent == emcys + 1);
  // When the controller comes back it hears the EMCY and stays stopped.
  rig.run_for(5 * kMs);
  CHECK(rig.in().has_emcy);
  // 0x8130 when it lost us, 0x0000 when it heard us again; the reason is kept.
  CHECK(rig.in().emcy_count == 2);
  CHECK(rig.in().last_emcy.is_reset());
  CHECK(rig.in().last_emcy_error.error_code == co::kEmcyHeartbeat);
  CHECK(rig.in().last_emcy_error.error_register == (co::kErrRegGeneric | co::kErrRegCommunication));
  CHECK(rig.in().estop);
}

TEST_CASE("RPDO timeout in the node drops its relays (EMCY 0x8250)", "[safety-io][mock]") {
  mocks::MemoryCanBus bus;
  mocks::MockSafetyNodeConfig mc;
  mocks::MockSafetyNode node(bus.endpoint(1), mc);
  auto& ctl = bus.endpoint(0);
  REQUIRE(ctl.open() == hal::CanStatus::Ok);
  REQUIRE(bus.endpoint(1).open() == hal::CanStatus::Ok);
  node.power_on(0);
  hal::CanFrame f;
  REQUIRE(co::encode_nmt(co::NmtCommand::Start, mc.node_id, f) == co::Error::Ok);
  REQUIRE(ctl.send(f) == hal::CanStatus::Ok);
  Nanoseconds t = kMs;
  auto heartbeat = [&] {
    hal::CanFrame hb;
    REQUIRE(co::encode_heartbeat(mc.controller_node_id, co::NmtState::Operational, hb) == co::Error::Ok);
    REQUIRE(ctl.send(hb) == hal::CanStatus::Ok);
  };
  REQUIRE(co::encode_rpdo1(mc.node_id, {true, true}, f) == co::Error::Ok);
  heartbeat();
  REQUIRE(ctl.send(f) == hal::CanStatus::Ok);
  node.step(t);
  CHECK(node.relay_outputs() == co::DigitalOutputs{true, true});
  // Heartbeats continue, RPDOs stop: after 50 ms the relays drop.
  for (int i = 0; i < 60; ++i) {
    t += kMs;
    if (i % 10 == 0) heartbeat();
    node.step(t);
  }
  CHECK(node.relay_outputs() == co::DigitalOutputs{false, false});
  bool saw_rpdo_timeout = false;
  hal::CanFrame rx;
  while (ctl.receive(rx, 0) == hal::CanStatus::Ok) {
    co::Emergency e;
    if (co::decode_emcy(rx, mc.node_id, e) == co::Error::Ok && e.error_code == co::kEmcyRpdoTimeout)
      saw_rpdo_timeout = true;
  }
  CHECK(saw_rpdo_timeout);
  // A malformed RPDO (2 bytes) is refused with EMCY 0x8210.
  hal::CanFrame bad;
  bad.id = co::kCobRpdo1Base + mc.node_id;
  bad.dlc = 2;
  bad.data[0] = 0x03;
  REQUIRE(ctl.send(bad) == hal::CanStatus::Ok);
  node.step(t + kMs);
  CHECK(node.counters().malformed_received == 1);
  bool saw_length = false;
  while (ctl.receive(rx, 0) == hal::CanStatus::Ok) {
    co::Emergency e;
    if (co::decode_emcy(rx, mc.node_id, e) == co::Error::Ok && e.error_code == co::kEmcyPdoLength) saw_length = true;
  }
  CHECK(saw_length);
}

TEST_CASE("NMT stop / pre-operational / reset on the mock node", "[mock][nmt]") {
  mocks::MemoryCanBus bus;
  mocks::MockSafetyNode node(bus.endpoint(1), {});
  auto& ctl = bus.endpoint(0);
  REQUIRE(ctl.open() == hal::CanStatus::Ok);
  REQUIRE(bus.endpoint(1).open() == hal::CanStatus::Ok);
  node.power_on(0);
  auto command = [&](co::NmtCommand c, std::uint8_t target, Nanoseconds t) {
    hal::CanFrame f;
    REQUIRE(co::encode_nmt(c, target, f) == co::Error::Ok);
    REQUIRE(ctl.send(f) == hal::CanStatus::Ok);
    node.step(t);
  };
  CHECK(node.nmt_state() == co::NmtState::PreOperational);
  command(co::NmtCommand::Start, 0, 1 * kMs);  // broadcast
  CHECK(node.nmt_state() == co::NmtState::Operational);
  command(co::NmtCommand::Stop, 17, 2 * kMs);  // another node: ignored
  CHECK(node.nmt_state() == co::NmtState::Operational);
  command(co::NmtCommand::Stop, 16, 3 * kMs);
  CHECK(node.nmt_state() == co::NmtState::Stopped);
  const auto tpdos = node.counters().tpdos_sent;
  for (Nanoseconds t = 4 * kMs; t < 50 * kMs; t += kMs) node.step(t);
  CHECK(node.counters().tpdos_sent == tpdos);  // no PDOs in stopped ...
  CHECK(node.counters().heartbeats_sent >= 4);  // ... but heartbeats
  command(co::NmtCommand::EnterPreOperational, 16, 51 * kMs);
  CHECK(node.nmt_state() == co::NmtState::PreOperational);
  command(co::NmtCommand::ResetNode, 16, 52 * kMs);
  CHECK(node.counters().boot_ups_sent == 2);
  CHECK(node.nmt_state() == co::NmtState::PreOperational);
}

namespace {
// A deterministic run with a script of everything; returns the per-tick cause words.
std::vector<std::uint32_t> scripted_run() {
  LockstepRig rig;
  std::vector<mocks::ScriptStep> script;
  auto at = [&](Nanoseconds t, mocks::ScriptAction a) {
    mocks::ScriptStep s;
    s.at = t;
    s.action = a;
    script.push_back(s);
    return &script.back();
  };
  at(100 * kMs, mocks::ScriptAction::EnableSwitchOn);
  at(150 * kMs, mocks::ScriptAction::PressEstop);
  at(200 * kMs, mocks::ScriptAction::ReleaseEstop);
  at(250 * kMs, mocks::ScriptAction::HeartbeatDropout)->duration = 45 * kMs;
  at(400 * kMs, mocks::ScriptAction::ErrorFrame)->error_classes = hal::kCanErrNoAck;
  at(450 * kMs, mocks::ScriptAction::BusOff);
  at(480 * kMs, mocks::ScriptAction::BusRestart);
  at(550 * kMs, mocks::ScriptAction::Emergency)->emcy.error_code = 0x5000;
  at(600 * kMs, mocks::ScriptAction::Emergency);  // reset
  at(650 * kMs, mocks::ScriptAction::Disconnect);
  at(700 * kMs, mocks::ScriptAction::Reconnect)->reboot = true;
  REQUIRE(rig.node.load_script(script));
  std::vector<std::uint32_t> trace;
  for (int i = 0; i < 900; ++i) {
    rig.tick();
    trace.push_back(rig.in().causes);
    if (i % 50 == 0) (void)rig.io.reset_latch(rig.now);
  }
  return trace;
}
}  // namespace

TEST_CASE("A scripted lockstep run is deterministic", "[safety-io][lockstep]") {
  const auto a = scripted_run();
  const auto b = scripted_run();
  CHECK(a == b);
  // And the script did happen: each cause kind appears somewhere in the trace.
  std::uint32_t seen = 0;
  for (auto c : a) seen |= c;
  CHECK((seen & hal::kCauseEstopPressed) != 0);
  CHECK((seen & hal::kCauseNoHeartbeat) != 0);
  CHECK((seen & hal::kCauseErrorFrame) != 0);
  CHECK((seen & hal::kCauseBusOff) != 0);
  CHECK((seen & hal::kCauseEmergency) != 0);
  CHECK((seen & hal::kCauseNodeNotOperational) != 0);
  CHECK(a.back() == 0);  // all healthy at the end
}

TEST_CASE("Fail-safe invariant under random faults: never healthy without fresh, healthy evidence",
          "[safety-io][faults]") {
  // A fixed-seed pseudo-random storm of faults. Whatever happens, whenever the inputs do not read
  // as e-stop, the evidence must be there: fresh operational heartbeat, fresh TPDO1 with the chain
  // closed, bus not off, no active EMCY.
  LockstepRig rig;
  rig.bring_up();
  std::uint32_t state = 12345u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;  // LCG (Numerical Recipes constants)
    return state >> 8;
  };
  int healthy_ticks = 0;
  for (int i = 0; i < 5000; ++i) {
    const std::uint32_t r = next() % 1000;
    if (r < 3) rig.node.press_estop();
    else if (r < 8) rig.node.release_estop();
    else if (r < 10) rig.node.inject_error_frame(hal::kCanErrProtocol);
    else if (r < 11) rig.node.inject_bus_off();
    else if (r < 14) rig.node.inject_bus_restart();
    else if (r < 16)
      rig.node.add_fault({mocks::FaultKind::Drop, static_cast<std::uint8_t>(1u + next() % 7u), rig.now,
                          rig.now + static_cast<Nanoseconds>(next() % 80) * kMs, 0, mocks::Corruption::DlcShort});
    else if (r < 17)
      rig.node.add_fault({mocks::FaultKind::Corrupt, mocks::kFrameTpdo, rig.now, rig.now + 5 * kMs, 0,
                          static_cast<mocks::Corruption>(next() % 5)});
    else if (r < 18) rig.node.clear_faults();
    else if (r < 19) rig.node.power_on(rig.now);
    else if (r < 40) (void)rig.io.reset_latch(rig.now);
    rig.tick();
    const auto& in = rig.in();
    if (!in.estop) {
      ++healthy_ticks;
      REQUIRE(in.node_heartbeat_healthy);
      REQUIRE(in.estop_chain_healthy);
      REQUIRE_FALSE(in.inputs_stale);
      REQUIRE(in.bus_state != hal::CanBusState::BusOff);
      REQUIRE(in.causes == 0);
      REQUIRE_FALSE(in.stop_latched);
    }
  }
  CHECK(healthy_ticks > 100);  // the storm left room for healthy operation, so the check had teeth
}

TEST_CASE("Deactivate: outputs off at the node, inputs read as e-stop", "[safety-io]") {
  LockstepRig rig;
  rig.bring_up();
  rig.io.set_outputs({true, true});
  rig.run_for(10 * kMs);
  REQUIRE(rig.node.relay_outputs() == co::DigitalOutputs{true, true});
  REQUIRE(rig.io.deactivate(rig.now) == SafetyIoStatus::Ok);
  CHECK(rig.io.commanded_outputs() == co::DigitalOutputs{false, false});
  CHECK(rig.in().estop);
  CHECK((rig.in().causes & hal::kCauseNotActive) != 0);
  rig.node.step(rig.now + kMs);
  CHECK(rig.node.relay_outputs() == co::DigitalOutputs{false, false});
  CHECK(rig.io.poll(rig.now + kMs) == SafetyIoStatus::NotActive);
  CHECK(rig.io.set_outputs({true, true}) == SafetyIoStatus::NotActive);
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::NotActive);
  // Activate again: a fresh start, latched until reset.
  REQUIRE(rig.io.activate(rig.now) == SafetyIoStatus::Ok);
  rig.io.set_outputs({false, false});
  rig.run_for(50 * kMs);
  CHECK(rig.in().causes == 0);
  CHECK(rig.in().stop_latched);
  CHECK(rig.io.reset_latch(rig.now) == SafetyIoStatus::Ok);
}

TEST_CASE("A flood of node frames in one poll is a fault, not fresh input", "[safety-io][faults]") {
  LockstepRig rig;
  rig.bring_up();
  hal::CanFrame pdo;
  REQUIRE(co::encode_tpdo1(rig.cfg.node_id, {true, false}, pdo) == co::Error::Ok);
  for (int i = 0; i < 100; ++i) REQUIRE(rig.transport.node_end().send(pdo) == hal::CanStatus::Ok);
  CHECK(rig.io.poll(rig.now) == SafetyIoStatus::ChannelError);
  CHECK((rig.in().causes & hal::kCauseChannelFault) != 0);
  CHECK(rig.in().estop);
  CHECK(std::string(rig.io.last_error()).find("more than 64 frames") != std::string::npos);
  rig.run_for(20 * kMs);  // drained: healthy again, the stop stays latched
  CHECK(rig.in().causes == 0);
  CHECK(rig.in().stop_latched);
}
