// Devices named when they fail (#15 point 8), for real on this machine: no /dev/ttyNOPE, no CAN kernel
// support (or no can0), no Falcon on the USB bus. What only the bridge PC can show (a device that opens
// and is ready) is in boards/README.md.
#include <catch2/catch.hpp>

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
