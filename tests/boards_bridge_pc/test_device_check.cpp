// Devices named when they fail (#15 point 8), for real on this machine: no /dev/ttyNOPE, no CAN kernel
// support (or no can0), no Falcon on the USB bus. What only the bridge PC can show (a device that opens
// and is ready) is in boards/README.md.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "vf2/boards/bridge_pc.hpp"

using namespace vf2;

TEST_CASE("Device check: every configured device that cannot be opened is named with what failed and why",
          "[site][devices]") {
  config::Config cfg;
  cfg.robot_link.port = "/dev/ttyNOPE";
  cfg.safety_io.interface = "vf2nocan0";
  cfg.falcon.serial_number = "NOPE1234";
  const std::vector<boards::DeviceCheck> checks = boards::check_devices(cfg);
  REQUIRE(checks.size() == 3);
  CHECK(checks[0].device == "robot link /dev/ttyNOPE (" + std::to_string(cfg.robot_link.baud) + " baud)");
  CHECK(checks[1].device == "safety node " + std::to_string(cfg.safety_io.node_id) + " on CAN interface vf2nocan0");
  CHECK(checks[2].device == "Falcon (USB, serial NOPE1234)");
  for (const auto& c : checks) {
    INFO(boards::format_device_check(c));
    CHECK_FALSE(c.ready);
    CHECK_FALSE(c.why.empty());
    CHECK(boards::format_device_check(c) == c.device + ": FAILED: " + c.why);
  }
  CHECK_THAT(checks[0].why, Catch::Matchers::Contains("/dev/ttyNOPE"));
  // Either this kernel has no SocketCAN at all, or it has no interface of that name: both say so.
  const bool no_af_can = checks[1].why.find("no SocketCAN (AF_CAN) support") != std::string::npos;
  const bool no_iface = checks[1].why.find("no network interface named \"vf2nocan0\"") != std::string::npos;
  CHECK((no_af_can || no_iface));
  CHECK_THAT(checks[2].why, Catch::Matchers::Contains("NOPE1234"));
}

TEST_CASE("Device check on inherited descriptors (fd:N): ready while the peers are there, never taking the "
          "daemon's descriptors, the peer gone named",
          "[site][devices][fd]") {
  int can_pair[2], falcon_pair[2];
  REQUIRE(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, can_pair) == 0);
  REQUIRE(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, falcon_pair) == 0);
  // The numbers the launcher would give (as vf2hil mock-safety-node --fd 40, mock-falcon --fd 41).
  REQUIRE(::dup2(can_pair[0], 40) == 40);
  REQUIRE(::dup2(falcon_pair[0], 41) == 41);
  ::close(can_pair[0]);
  ::close(falcon_pair[0]);
  config::Config cfg;
  cfg.robot_link.port = "/dev/ttyNOPE";
  cfg.safety_io.interface = "fd:40";
  cfg.falcon.device = "fd:41";
  std::vector<boards::DeviceCheck> checks = boards::check_devices(cfg);
  REQUIRE(checks.size() == 3);
  CHECK(boards::format_device_check(checks[1]) == "safety node 16 on fd:40 (an inherited socketpair): ready");
  CHECK(boards::format_device_check(checks[2]) == "Falcon (fd:41, an inherited socketpair): ready");
  // Checked on duplicates: the descriptors stay the daemon's, and a second check finds them again.
  CHECK(::fcntl(40, F_GETFD) >= 0);
  CHECK(::fcntl(41, F_GETFD) >= 0);
  checks = boards::check_devices(cfg);
  CHECK(checks[1].ready);
  CHECK(checks[2].ready);
  // The mocks gone: each line FAILED, saying the other end closed it.
  ::close(can_pair[1]);
  ::close(falcon_pair[1]);
  checks = boards::check_devices(cfg);
  CHECK_FALSE(checks[1].ready);
  CHECK_FALSE(checks[2].ready);
  CHECK_THAT(checks[1].why, Catch::Matchers::Contains("descriptor 40 has closed it"));
  CHECK_THAT(checks[2].why, Catch::Matchers::Contains("descriptor 41 has closed it"));
  ::close(40);
  ::close(41);
  // Not open at all (vf2d started without the mocks).
  checks = boards::check_devices(cfg);
  CHECK_THAT(checks[1].why, Catch::Matchers::Contains("descriptor 40 is not open"));
  CHECK_THAT(checks[2].why, Catch::Matchers::Contains("descriptor 41 is not open"));
}
