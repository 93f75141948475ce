// The SocketCAN backend. Tests tagged [kernel-can] need a kernel with AF_CAN and a (v)can
// interface (VF2_CAN_INTERFACE, default vcan0); without them they WARN the reason and return
// (Catch2 v2 has no SKIP). The other tests run everywhere: argument checks, and — on a kernel
// without CAN, like the build machine — the clear "no SocketCAN" message.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "vf2/drivers/estop_can/fd_can_io.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/drivers/estop_can/socketcan_channel.hpp"
#include "vf2/mocks/mock_safety_node.hpp"

using namespace vf2;
using drivers::estop_can::SocketCanChannel;
using hal::CanFrame;
using hal::CanStatus;
namespace co = vf2::hal::canopen;
constexpr hal::Nanoseconds kMs = hal::kNsPerMs;

namespace {
std::string test_interface() {
  const char* env = std::getenv("VF2_CAN_INTERFACE");
  return env != nullptr && *env != '\0' ? env : "vcan0";
}

// True when a kernel CAN bus is there to test on; otherwise WARNs why (the test then returns).
bool kernel_can_available() {
  std::string why;
  if (!SocketCanChannel::kernel_supports_can(&why)) {
    WARN("SKIPPED: " << why << " -- run on a machine with SocketCAN: sudo modprobe vcan && sudo ip link add dev "
                     << test_interface() << " type vcan && sudo ip link set up " << test_interface());
    return false;
  }
  SocketCanChannel probe(test_interface());
  if (probe.open() != CanStatus::Ok) {
    WARN("SKIPPED: " << probe.last_error());
    return false;
  }
  return true;
}
}  // namespace

TEST_CASE("SocketCAN: bad interface names are refused before any system call", "[can][socketcan]") {
  SocketCanChannel empty("");
  CHECK(empty.open() == CanStatus::InvalidArgument);
  SocketCanChannel too_long("a_very_long_can_if0");  // 19 > 15 characters
  CHECK(too_long.open() == CanStatus::InvalidArgument);
  CHECK(std::string(too_long.last_error()).find("invalid") != std::string::npos);
  CanFrame f;
  CHECK(too_long.send(f) == CanStatus::NotOpen);
  CHECK(too_long.receive(f, 0) == CanStatus::NotOpen);
}

TEST_CASE("SocketCAN: open() fails clearly where the kernel has no CAN support", "[can][socketcan]") {
  SocketCanChannel ch(test_interface());
  const CanStatus s = ch.open();
  const std::string msg = ch.last_error();
  if (SocketCanChannel::kernel_supports_can()) {
    // A CAN kernel: either the interface is there (Ok) or the message names it and says how to add it.
    if (s != CanStatus::Ok) {
      CHECK(s == CanStatus::NoSuchInterface);
      CHECK(msg.find("if_nametoindex(\"" + test_interface() + "\")") != std::string::npos);
      CHECK(msg.find("ip link add dev vcan0 type vcan") != std::string::npos);
    }
    return;
  }
  CHECK(s == CanStatus::Unsupported);
  CHECK_FALSE(ch.is_open());
  // Which call failed, the errno text, and how to get CAN on site.
  CHECK(msg.find("socket(PF_CAN, SOCK_RAW, CAN_RAW) failed") != std::string::npos);
  CHECK(msg.find("Address family not supported by protocol") != std::string::npos);
  CHECK(msg.find("no SocketCAN (AF_CAN) support") != std::string::npos);
  CHECK(msg.find("modprobe vcan") != std::string::npos);
  CHECK(msg.find("ip link set can0 type can bitrate") != std::string::npos);
  // And the safety node on top of it refuses to configure, passing the message on.
  config::SafetyIoConfig cfg;
  cfg.interface = test_interface();
  drivers::estop_can::SafetyIoNode io(ch, cfg);
  CHECK(io.configure() == hal::SafetyIoStatus::ChannelError);
  CHECK(std::string(io.last_error()).find("no SocketCAN") != std::string::npos);
  CHECK(io.inputs().estop);
}

TEST_CASE("[kernel-can] SocketCAN on vcan: send/receive, filters, timeout", "[kernel-can]") {
  if (!kernel_can_available()) return;
  SocketCanChannel a(test_interface()), b(test_interface());
  REQUIRE(a.open() == CanStatus::Ok);
  REQUIRE(b.open() == CanStatus::Ok);
  CanFrame got;
  while (b.receive(got, 0) == CanStatus::Ok) {}  // drain other traffic
  CanFrame hb;
  REQUIRE(co::encode_heartbeat(16, co::NmtState::Operational, hb) == co::Error::Ok);
  REQUIRE(a.send(hb) == CanStatus::Ok);
  REQUIRE(b.receive(got, 100 * kMs) == CanStatus::Ok);
  CHECK(got == hb);
  const hal::CanFilter only_pdo{0x190, 0x7FF, false, false};
  REQUIRE(b.set_filters(std::span<const hal::CanFilter>(&only_pdo, 1)) == CanStatus::Ok);
  REQUIRE(a.send(hb) == CanStatus::Ok);
  CanFrame pdo;
  REQUIRE(co::encode_tpdo1(16, {true, true}, pdo) == co::Error::Ok);
  REQUIRE(a.send(pdo) == CanStatus::Ok);
  REQUIRE(b.receive(got, 100 * kMs) == CanStatus::Ok);
  CHECK(got == pdo);
  CHECK(b.receive(got, 5 * kMs) == CanStatus::Timeout);
  CHECK(a.send(hal::make_error_frame(hal::kCanErrBusOff)) == CanStatus::InvalidArgument);
  REQUIRE(b.set_error_mask(drivers::estop_can::SafetyIoNode::kErrorMask) == CanStatus::Ok);
}

TEST_CASE("[kernel-can] SafetyIoNode and MockSafetyNode over vcan", "[kernel-can]") {
  if (!kernel_can_available()) return;
  SocketCanChannel ctl(test_interface()), node_end(test_interface());
  REQUIRE(node_end.open() == CanStatus::Ok);
  config::SafetyIoConfig cfg;
  cfg.interface = test_interface();
  cfg.node_heartbeat_timeout_ms = 500;  // wall-clock on a shared machine: generous
  cfg.tpdo_stale_timeout_ms = 500;
  drivers::estop_can::SafetyIoNode io(ctl, cfg);
  mocks::MockSafetyNodeConfig mc;
  mc.controller_heartbeat_timeout = 500 * kMs;
  mc.rpdo_timeout = 500 * kMs;
  mocks::MockSafetyNode node(node_end, mc);
  REQUIRE(io.configure() == hal::SafetyIoStatus::Ok);
  node.power_on(drivers::estop_can::monotonic_now());
  REQUIRE(io.activate(drivers::estop_can::monotonic_now()) == hal::SafetyIoStatus::Ok);
  const hal::Nanoseconds end = drivers::estop_can::monotonic_now() + 3 * hal::kNsPerSec;
  bool up = false;
  while (!up && drivers::estop_can::monotonic_now() < end) {
    node.step(drivers::estop_can::monotonic_now());
    io.poll(drivers::estop_can::monotonic_now());
    up = io.inputs().causes == 0;
    hal::CanFrame ignored;
    (void)ctl.receive(ignored, 0);  // nothing: poll() drained it
    struct timespec ts{0, 1000000};
    nanosleep(&ts, nullptr);
  }
  REQUIRE(up);
  CHECK(node.nmt_state() == co::NmtState::Operational);
  CHECK(io.reset_latch(drivers::estop_can::monotonic_now()) == hal::SafetyIoStatus::Ok);
}
