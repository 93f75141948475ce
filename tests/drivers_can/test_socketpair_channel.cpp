// The socketpair CAN backend: the bytes on the socket are `struct can_frame`, filters/error mask/
// bus-off behave like a kernel CAN socket, the peer closing reads as Disconnected, and a real-time
// exchange of SafetyIoNode with MockSafetyNode over it (two threads, wall-clock time).
#include <catch2/catch.hpp>

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "vf2/drivers/estop_can/linux_can_frame.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/drivers/estop_can/socketpair_can_channel.hpp"
#include "vf2/mocks/mock_safety_node.hpp"

using namespace vf2;
using drivers::estop_can::SocketpairCanChannel;
using hal::CanFrame;
using hal::CanStatus;
namespace co = vf2::hal::canopen;
constexpr hal::Nanoseconds kMs = hal::kNsPerMs;

TEST_CASE("struct can_frame conversion: layout and flags", "[can][socketpair]") {
  CanFrame f;
  f.id = 0x190;
  f.dlc = 1;
  f.data[0] = 0x03;
  const struct can_frame raw = drivers::estop_can::to_linux(f);
  unsigned char bytes[sizeof raw];
  std::memcpy(bytes, &raw, sizeof raw);
  REQUIRE(sizeof raw == 16);
  // can_id in host order (x86/arm little-endian), len at byte 4, data from byte 8.
  CHECK(bytes[0] == 0x90);
  CHECK(bytes[1] == 0x01);
  CHECK(bytes[4] == 1);
  CHECK(bytes[8] == 0x03);

  CanFrame ext;
  ext.id = 0x18DAF110;
  ext.flags = hal::kCanFlagExtended;
  ext.dlc = 8;
  CHECK(drivers::estop_can::to_linux(ext).can_id == (0x18DAF110u | CAN_EFF_FLAG));
  CanFrame rtr;
  rtr.id = 0x710;
  rtr.flags = hal::kCanFlagRemote;
  CHECK(drivers::estop_can::to_linux(rtr).can_id == (0x710u | CAN_RTR_FLAG));
  const CanFrame err = hal::make_error_frame(hal::kCanErrBusOff);
  CHECK(drivers::estop_can::to_linux(err).can_id == (CAN_ERR_FLAG | CAN_ERR_BUSOFF));

  CanFrame back;
  for (const CanFrame& g : {f, ext, rtr, err}) {
    REQUIRE(drivers::estop_can::from_linux(drivers::estop_can::to_linux(g), back));
    CHECK(back == g);
  }
  struct can_frame bad = drivers::estop_can::to_linux(f);
  bad.len = 9;
  CHECK_FALSE(drivers::estop_can::from_linux(bad, back));
  bad = drivers::estop_can::to_linux(f);
  bad.can_id = 0x1234;  // 13 bits in a standard frame
  CHECK_FALSE(drivers::estop_can::from_linux(bad, back));
}

TEST_CASE("Socketpair channel carries struct can_frame datagrams", "[can][socketpair]") {
  SocketpairCanChannel a, b;
  REQUIRE(SocketpairCanChannel::create_pair(a, b) == CanStatus::Ok);
  CHECK(a.is_open());
  CHECK(b.is_open());
  CanFrame f;
  REQUIRE(co::encode_heartbeat(16, co::NmtState::Operational, f) == co::Error::Ok);
  REQUIRE(a.send(f) == CanStatus::Ok);
  // Read b's socket directly: exactly one 16-byte struct can_frame.
  struct can_frame raw;
  const ssize_t n = recv(b.fd(), &raw, sizeof raw + 4, MSG_DONTWAIT);
  REQUIRE(n == 16);
  CHECK(raw.can_id == 0x710u);
  CHECK(raw.len == 1);
  CHECK(raw.data[0] == 0x05);
  // And a raw struct written by anyone is received as a frame.
  raw.can_id = 0x190;
  raw.data[0] = 0x01;
  REQUIRE(send(b.fd(), &raw, sizeof raw, 0) == 16);
  CanFrame got;
  REQUIRE(a.receive(got, 10 * kMs) == CanStatus::Ok);
  CHECK(got.id == 0x190u);
  CHECK(got.data[0] == 0x01);
  CHECK(a.stats().rx_frames == 1);
  CHECK(a.stats().tx_frames == 1);
}

TEST_CASE("Socketpair channel: timeout, filters, error mask, malformed bytes", "[can][socketpair]") {
  SocketpairCanChannel a, b;
  REQUIRE(SocketpairCanChannel::create_pair(a, b) == CanStatus::Ok);
  CanFrame got;
  CHECK(a.receive(got, 0) == CanStatus::Timeout);
  CHECK(a.receive(got, 2 * kMs) == CanStatus::Timeout);  // waited, nothing came

  const hal::CanFilter only_hb{0x710, 0x7FF, false, false};
  REQUIRE(a.set_filters(std::span<const hal::CanFilter>(&only_hb, 1)) == CanStatus::Ok);
  CanFrame pdo;
  REQUIRE(co::encode_tpdo1(16, {true, false}, pdo) == co::Error::Ok);
  CanFrame hb;
  REQUIRE(co::encode_heartbeat(16, co::NmtState::Operational, hb) == co::Error::Ok);
  REQUIRE(b.send(pdo) == CanStatus::Ok);
  REQUIRE(b.send(hb) == CanStatus::Ok);
  REQUIRE(a.receive(got, 10 * kMs) == CanStatus::Ok);
  CHECK(got == hb);  // the PDO was filtered out
  CHECK(a.stats().rx_filtered == 1);

  // Error frames: not delivered until subscribed, but they move the bus state either way.
  REQUIRE(b.send(hal::make_error_frame(hal::kCanErrProtocol)) == CanStatus::Ok);
  CHECK(a.receive(got, 2 * kMs) == CanStatus::Timeout);
  REQUIRE(a.set_error_mask(hal::kCanErrAllClasses) == CanStatus::Ok);
  REQUIRE(b.send(hal::make_error_frame(0, hal::kCanCtrlRxPassive)) == CanStatus::Ok);
  REQUIRE(a.receive(got, 10 * kMs) == CanStatus::Ok);
  CHECK(got.error());
  CHECK(a.bus_state() == hal::CanBusState::ErrorPassive);

  // Bytes that are not a can_frame are counted and skipped.
  const unsigned char junk[5] = {1, 2, 3, 4, 5};
  REQUIRE(send(b.fd(), junk, sizeof junk, 0) == 5);
  REQUIRE(b.send(hb) == CanStatus::Ok);
  REQUIRE(a.receive(got, 10 * kMs) == CanStatus::Ok);
  CHECK(got == hb);
  CHECK(a.stats().rx_malformed == 1);

  CanFrame too_long = hb;
  too_long.dlc = 9;
  CHECK(a.send(too_long) == CanStatus::InvalidArgument);
}

TEST_CASE("Socketpair channel: bus-off refuses sends and loses frames until restart", "[can][socketpair][bus-off]") {
  SocketpairCanChannel a, b;
  REQUIRE(SocketpairCanChannel::create_pair(a, b) == CanStatus::Ok);
  REQUIRE(a.set_error_mask(hal::kCanErrAllClasses) == CanStatus::Ok);
  REQUIRE(b.send(hal::make_error_frame(hal::kCanErrBusOff)) == CanStatus::Ok);
  CanFrame got;
  REQUIRE(a.receive(got, 10 * kMs) == CanStatus::Ok);
  CHECK(a.bus_state() == hal::CanBusState::BusOff);
  CanFrame hb;
  REQUIRE(co::encode_heartbeat(1, co::NmtState::Operational, hb) == co::Error::Ok);
  CHECK(a.send(hb) == CanStatus::BusOff);
  REQUIRE(b.send(hb) == CanStatus::Ok);
  REQUIRE(b.send(hal::make_error_frame(hal::kCanErrRestarted)) == CanStatus::Ok);
  REQUIRE(a.receive(got, 10 * kMs) == CanStatus::Ok);
  CHECK(got.error());  // the heartbeat before it was lost
  CHECK(a.stats().rx_lost_bus_off == 1);
  CHECK(a.bus_state() == hal::CanBusState::ErrorActive);
  CHECK(a.send(hb) == CanStatus::Ok);
}

TEST_CASE("Socketpair channel: the peer closing reads as Disconnected", "[can][socketpair]") {
  SocketpairCanChannel a, b;
  REQUIRE(SocketpairCanChannel::create_pair(a, b) == CanStatus::Ok);
  b.close();
  CanFrame got;
  CHECK(a.receive(got, 5 * kMs) == CanStatus::Disconnected);
  CHECK(std::string(a.last_error()).find("peer closed") != std::string::npos);
  CanFrame hb;
  REQUIRE(co::encode_heartbeat(1, co::NmtState::Operational, hb) == co::Error::Ok);
  CHECK(a.send(hb) == CanStatus::Disconnected);
  CHECK(b.send(hb) == CanStatus::NotOpen);
  SocketpairCanChannel lone;
  CHECK(lone.open() == CanStatus::NotOpen);
  CHECK(std::string(lone.last_error()).find("create_pair") != std::string::npos);
}

TEST_CASE("SafetyIoNode: a disconnected channel reads as e-stop", "[safety-io][socketpair]") {
  SocketpairCanChannel ctl, peer;
  REQUIRE(SocketpairCanChannel::create_pair(ctl, peer) == CanStatus::Ok);
  config::SafetyIoConfig cfg;
  drivers::estop_can::SafetyIoNode io(ctl, cfg);
  REQUIRE(io.configure() == hal::SafetyIoStatus::Ok);
  REQUIRE(io.activate(0) == hal::SafetyIoStatus::Ok);
  peer.close();
  CHECK(io.poll(kMs) == hal::SafetyIoStatus::ChannelError);
  CHECK((io.inputs().causes & hal::kCauseChannelFault) != 0);
  CHECK(io.inputs().estop);
  CHECK(std::string(io.last_error()).find("CAN") != std::string::npos);
}

TEST_CASE("Real-time exchange over a socketpair: node thread and controller thread", "[safety-io][socketpair][realtime]") {
  // Wall-clock time on a loaded machine: generous timeouts so scheduling jitter cannot trip a
  // healthy link; what is checked is the exchange, never its speed.
  SocketpairCanChannel ctl, node_end;
  REQUIRE(SocketpairCanChannel::create_pair(ctl, node_end) == CanStatus::Ok);
  config::SafetyIoConfig cfg;
  cfg.node_heartbeat_timeout_ms = 1000;
  cfg.tpdo_stale_timeout_ms = 1000;
  mocks::MockSafetyNodeConfig mc;
  mc.controller_heartbeat_timeout = 1000 * kMs;
  mc.rpdo_timeout = 1000 * kMs;
  mocks::MockSafetyNode node(node_end, mc);
  drivers::estop_can::SafetyIoNode io(ctl, cfg);
  REQUIRE(io.configure() == hal::SafetyIoStatus::Ok);

  std::atomic<bool> stop{false};
  std::atomic<bool> press{false};
  std::thread node_thread([&] {
    node.power_on(drivers::estop_can::monotonic_now());
    bool pressed = false;
    while (!stop.load()) {
      if (press.load() && !pressed) {
        node.press_estop();
        pressed = true;
      }
      node.step(drivers::estop_can::monotonic_now());
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });

  auto poll_until = [&](auto pred, hal::Nanoseconds limit) {
    const hal::Nanoseconds end = drivers::estop_can::monotonic_now() + limit;
    while (drivers::estop_can::monotonic_now() < end) {
      io.poll(drivers::estop_can::monotonic_now());
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  };

  REQUIRE(io.activate(drivers::estop_can::monotonic_now()) == hal::SafetyIoStatus::Ok);
  const bool up = poll_until([&] { return io.inputs().causes == 0; }, 5 * hal::kNsPerSec);
  bool reset = false, estop_seen = false;
  if (up) {
    reset = io.reset_latch(drivers::estop_can::monotonic_now()) == hal::SafetyIoStatus::Ok;
    io.set_outputs({true, false});
    poll_until([&] { return false; }, 50 * kMs);
    press.store(true);
    estop_seen = poll_until([&] { return (io.inputs().causes & hal::kCauseEstopPressed) != 0; }, 5 * hal::kNsPerSec);
  }
  stop.store(true);
  node_thread.join();

  REQUIRE(up);
  CHECK(reset);
  CHECK(estop_seen);
  CHECK(io.inputs().stop_latched);
  CHECK(io.counters().heartbeats_received >= 3);
  CHECK(io.counters().tpdos_received >= 3);
  CHECK(io.counters().malformed_frames == 0);
  CHECK(node.counters().rpdos_received >= 1);
  CHECK(node.counters().controller_heartbeats_received >= 3);
}
