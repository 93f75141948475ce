// The viewer server's pieces that need no network: the RFC 6455 accept key (SHA-1 + base64 by hand),
// the loopback rule, and the refusal to listen beyond loopback without a token.
#include <catch2/catch.hpp>

#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/viewer/channels.hpp"
#include "vf2/viewer/view_server.hpp"

using namespace vf2::viewer;

TEST_CASE("websocket_accept gives RFC 6455's worked example (section 1.3)") {
  CHECK(websocket_accept("dGhlIHNhbXBsZSBub25jZQ==") == "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
  CHECK(websocket_accept("x3JJHMbDL1EzLkh9GBhXDw==") == "HSmrc0sMlYUkAGmm5OPpG2HaGWk=");  // RFC 6455 §4.2.2
}

TEST_CASE("loopback addresses are 127/8 and ::1 and localhost and nothing else") {
  CHECK(is_loopback_address("127.0.0.1"));
  CHECK(is_loopback_address("127.1.2.3"));
  CHECK(is_loopback_address("::1"));
  CHECK(is_loopback_address("localhost"));
  CHECK_FALSE(is_loopback_address("0.0.0.0"));
  CHECK_FALSE(is_loopback_address("192.168.1.10"));
  CHECK_FALSE(is_loopback_address("128.0.0.1"));
}

TEST_CASE("the server refuses to listen beyond loopback without a token, and names why") {
  vf2::runtime::ViewPublisher pub;
  ViewServerConfig cfg;
  cfg.bind = "0.0.0.0";
  ViewServer server(pub, cfg);
  std::string error;
  CHECK_FALSE(server.start(error));
  CHECK(error == "the viewer may listen on 0.0.0.0 only with a token ([viewer] token or --view-token): it binds 127.0.0.1 otherwise");
}

TEST_CASE("with a token the server may listen on another address") {
  vf2::runtime::ViewPublisher pub;
  ViewServerConfig cfg;
  cfg.bind = "0.0.0.0";
  cfg.token = "s3cret";
  ViewServer server(pub, cfg);
  std::string error;
  REQUIRE(server.start(error));
  CHECK(server.port() != 0);
  CHECK(server.url() == "http://0.0.0.0:" + std::to_string(server.port()) + "/?token=s3cret");
  server.stop();
}

TEST_CASE("a viewer rate of 0 Hz is refused") {
  vf2::runtime::ViewPublisher pub;
  ViewServerConfig cfg;
  cfg.rate_hz = 0.0;
  ViewServer server(pub, cfg);
  std::string error;
  CHECK_FALSE(server.start(error));
  CHECK(error == "viewer rate 0.000000 Hz is out of range (0, 1000]");
}

TEST_CASE("clearance colours are red at D_min and yellow at 0.1 m and green from 0.3 m and grey without an obstacle") {
  CHECK(clearance_colour(true, 0.0) == std::array<double, 3>{1.0, 0.0, 0.0});
  CHECK(clearance_colour(true, -0.01) == std::array<double, 3>{1.0, 0.0, 0.0});
  const auto y = clearance_colour(true, 0.1);
  CHECK(y[0] == Approx(1.0));
  CHECK(y[1] == Approx(1.0));
  CHECK(clearance_colour(true, 0.5) == std::array<double, 3>{0.0, 1.0, 0.0});
  CHECK(clearance_colour(false, 0.0) == std::array<double, 3>{0.55, 0.6, 0.55});
}

TEST_CASE("the log channel names supervisor transitions with their reason and the e-stop edges") {
  LogFromSnapshots log;
  vf2::runtime::ViewSnapshot s;
  s.state = static_cast<std::uint8_t>(vf2::SafetyState::Teleop);
  s.estop_ok = true;
  auto first = log.next(s);
  REQUIRE(first.size() == 1);
  CHECK(first[0].message == "supervisor: Teleop (none)");
  s.state = static_cast<std::uint8_t>(vf2::SafetyState::EStopLatched);
  s.reason = static_cast<std::uint8_t>(vf2::SafetyReason::EStop);
  s.estop_ok = false;
  auto lines = log.next(s);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0].level == 4);
  CHECK(lines[0].message == std::string("supervisor: Teleop -> ") + vf2::to_string(vf2::SafetyState::EStopLatched) + " (" +
                                vf2::to_string(vf2::SafetyReason::EStop) + ")");
  CHECK(lines[1].message == "e-stop pressed");
  CHECK(log.next(s).empty());
}

#include "vf2/config/config.hpp"

TEST_CASE("the configuration refuses a viewer beyond loopback without a token") {
  const auto r = vf2::config::load_config("[viewer]\nport = 8080\nbind = \"0.0.0.0\"\n", "site.toml");
  CHECK_FALSE(r.ok());
  CHECK(r.diagnostics.to_string().find("viewer.bind") != std::string::npos);
  CHECK(r.diagnostics.to_string().find("a viewer beyond loopback needs [viewer] token") != std::string::npos);
  const auto ok = vf2::config::load_config("[viewer]\nport = 8080\nbind = \"0.0.0.0\"\ntoken = \"s3cret\"\n", "site.toml");
  CHECK(ok.ok());
  CHECK(ok.config.viewer.port == 8080);
  CHECK(ok.config.viewer.token == "s3cret");
  const auto none = vf2::config::load_config("", "site.toml");
  CHECK(none.config.viewer.port == 0);
  CHECK(none.config.viewer.bind == "127.0.0.1");
}
