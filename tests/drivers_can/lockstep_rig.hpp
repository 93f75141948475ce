#pragma once
// The lockstep test rig: SafetyIoNode (controller side) and MockSafetyNode on the in-memory bus,
// stepped on simulated time in 1 ms ticks — the node steps first, then the controller polls at the
// same instant, so a frame sent by the node in a tick is seen by the controller in that tick.
#include <catch2/catch.hpp>

#include "vf2/config/safety_io_config.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/drivers/estop_can/socketpair_can_channel.hpp"
#include "vf2/mocks/memory_can_bus.hpp"
#include "vf2/mocks/mock_safety_node.hpp"

namespace vf2::test {

using hal::Nanoseconds;
inline constexpr Nanoseconds kMs = hal::kNsPerMs;

inline mocks::MockSafetyNodeConfig mock_config_for(const config::SafetyIoConfig& c) {
  mocks::MockSafetyNodeConfig m;
  m.node_id = c.node_id;
  m.controller_node_id = c.controller_node_id;
  m.heartbeat_period = c.node_heartbeat_period_ms * kMs;
  m.tpdo_event_timer = c.tpdo_event_timer_ms * kMs;
  return m;
}

// Where the frames travel: the in-memory bus, or a real socketpair stepped on simulated time
// (the kernel buffers make a sent frame readable at once, so lockstep holds there too).
struct MemoryTransport {
  mocks::MemoryCanBus bus;
  hal::CanChannel& controller_end() { return bus.endpoint(0); }
  hal::CanChannel& node_end() { return bus.endpoint(1); }
};
struct SocketpairTransport {
  SocketpairTransport() { REQUIRE(drivers::estop_can::SocketpairCanChannel::create_pair(a, b) == hal::CanStatus::Ok); }
  drivers::estop_can::SocketpairCanChannel a, b;
  hal::CanChannel& controller_end() { return a; }
  hal::CanChannel& node_end() { return b; }
};

template <typename Transport>
struct BasicRig {
  explicit BasicRig(config::SafetyIoConfig c = {})
      : cfg(c), node(transport.node_end(), mock_config_for(c)), io(transport.controller_end(), cfg) {
    REQUIRE(io.configure() == hal::SafetyIoStatus::Ok);
    REQUIRE(transport.node_end().open() == hal::CanStatus::Ok);
    node.power_on(now);
    REQUIRE(io.activate(now) == hal::SafetyIoStatus::Ok);
  }

  void tick() {
    node.step(now);
    last_poll = io.poll(now);
    now += tick_length;
  }
  void run_for(Nanoseconds d) {
    const Nanoseconds end = now + d;
    while (now < end) tick();
  }
  // Ticks until `pred` holds (true) or `limit` passed (false). `now` is then the tick after it held.
  template <typename Pred>
  bool run_until(Pred pred, Nanoseconds limit) {
    const Nanoseconds end = now + limit;
    while (now < end) {
      tick();
      if (pred()) return true;
    }
    return false;
  }
  // Node operational, inputs fresh and healthy, latch reset.
  void bring_up() {
    run_for(50 * kMs);
    REQUIRE(node.nmt_state() == hal::canopen::NmtState::Operational);
    REQUIRE(io.inputs().causes == 0);
    REQUIRE(io.reset_latch(now) == hal::SafetyIoStatus::Ok);
    REQUIRE_FALSE(io.inputs().estop);
  }
  [[nodiscard]] const hal::SafetyInputs& in() const { return io.inputs(); }
  [[nodiscard]] bool has(std::uint32_t cause) const { return (io.inputs().causes & cause) != 0; }

  config::SafetyIoConfig cfg;
  Transport transport;
  mocks::MockSafetyNode node;
  drivers::estop_can::SafetyIoNode io;
  Nanoseconds now = 0;
  Nanoseconds tick_length = kMs;
  hal::SafetyIoStatus last_poll = hal::SafetyIoStatus::Ok;
};

using LockstepRig = BasicRig<MemoryTransport>;

}  // namespace vf2::test
