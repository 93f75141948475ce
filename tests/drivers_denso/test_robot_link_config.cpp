// [robot_link] reader: defaults, a good site file, and bad-value fixtures with the exact diagnostics.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "vf2/config/reader.hpp"
#include "vf2/config/robot_link_config.hpp"
#include "vf2/hal/line_protocol.hpp"

using namespace vf2::config;

namespace {
struct Read {
  RobotLinkConfig cfg;
  Diagnostics diag;
};
Read read_text(const std::string& text, const std::string& file) {
  Read r;
  auto table = parse_toml(text, file, r.diag);
  REQUIRE(table.has_value());
  Section s(table->get_as<toml::table>("robot_link"), "robot_link", file, &r.diag);
  r.cfg = read_robot_link(s);
  return r;
}
Read read_fixture(const std::string& name) {
  std::ifstream in(std::string(VF2_DENSO_FIXTURES) + "/" + name);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return read_text(ss.str(), name);
}
const Diagnostic* find(const std::vector<Diagnostic>& list, const std::string& key) {
  for (const auto& d : list)
    if (d.key == key) return &d;
  return nullptr;
}
}  // namespace

TEST_CASE("robot_link defaults: closed loop, 38400 baud, 2.7 ms response, 25 % override") {
  const Read r = read_text("", "empty.toml");
  CHECK(r.diag.ok());
  CHECK(r.diag.warnings.empty());
  CHECK(r.cfg.port == "/dev/ttyUSB0");
  CHECK(r.cfg.backend == SerialBackend::Auto);
  CHECK(r.cfg.baud == 38'400);
  CHECK(r.cfg.mode == RobotLinkMode::ClosedLoop);
  CHECK(r.cfg.response_time_s == Approx(0.0027));
  CHECK(r.cfg.speed_override == Approx(0.25));
  CHECK(r.cfg.reply_timeout_s == 0.0);
  // Derived reply timeout: 1.5 × (149 × 10 / 38400 + 0.0027) + 0.005 = 0.067255 s.
  CHECK(effective_reply_timeout_s(r.cfg) == Approx(1.5 * (1490.0 / 38400.0 + 0.0027) + 0.005));
}

TEST_CASE("robot_link frame sizes used for timing equal the codec's") {
  CHECK(kJointCommandBytes == vf2::hal::line::kJointFrameBytes);
  CHECK(kClosedLoopExchangeBytes ==
        vf2::hal::line::kJointFrameBytes + vf2::hal::line::kQueryFrameBytes + vf2::hal::line::kStateFrameBytes);
  CHECK(wire_time_s(66, 115'200) ==
        Approx(static_cast<double>(vf2::hal::line::wire_time(66, 115'200)) * 1e-9).margin(1e-9));
}

TEST_CASE("robot_link good site file reads into SI units") {
  const Read r = read_fixture("robot_link_good.toml");
  INFO(r.diag.to_string());
  CHECK(r.diag.ok());
  CHECK(r.diag.warnings.empty());
  CHECK(r.cfg.backend == SerialBackend::LibSerialPort);
  CHECK(r.cfg.baud == 38'400);
  CHECK(r.cfg.mode == RobotLinkMode::OpenLoop);
  CHECK(r.cfg.period_s == Approx(0.025));
  CHECK(r.cfg.silence_timeout_s == Approx(0.4));
  CHECK(r.cfg.heartbeat_period_s == Approx(0.15));
  CHECK(r.cfg.speed_override == Approx(0.5));
}

TEST_CASE("robot_link bad values: each named with file, line, value and what is allowed") {
  const Read r = read_fixture("robot_link_bad.toml");
  INFO(r.diag.to_string());
  CHECK_FALSE(r.diag.ok());
  const auto* port = find(r.diag.errors, "robot_link.port");
  REQUIRE(port);
  CHECK(port->line == 3);
  CHECK(port->message == "must name a serial device");
  const auto* backend = find(r.diag.errors, "robot_link.backend");
  REQUIRE(backend);
  CHECK(backend->value == "\"usb\"");
  CHECK(backend->message.find("auto | libserialport | termios") != std::string::npos);
  const auto* baud = find(r.diag.errors, "robot_link.baud");
  REQUIRE(baud);
  CHECK(baud->line == 5);
  CHECK(baud->value == "12345");
  CHECK(baud->message == "not a standard rate; allowed: 9600 | 19200 | 38400 | 57600 | 115200");
  const auto* mode = find(r.diag.errors, "robot_link.mode");
  REQUIRE(mode);
  CHECK(mode->message.find("open_loop | closed_loop") != std::string::npos);
  const auto* period = find(r.diag.errors, "robot_link.period_ms");
  REQUIRE(period);
  CHECK(period->line == 7);
  CHECK(period->message.find("[1, 1000]") != std::string::npos);
  const auto* resp = find(r.diag.errors, "robot_link.response_time_ms");
  REQUIRE(resp);
  CHECK(resp->value == "-1");
  const auto* speed = find(r.diag.errors, "robot_link.speed_override_percent");
  REQUIRE(speed);
  CHECK(speed->value == "150");
  CHECK(speed->message.find("[1, 100]") != std::string::npos);
  const Diagnostic* unknown = nullptr;
  for (const auto& d : r.diag.errors)
    if (d.key.find("baudrate") != std::string::npos) unknown = &d;
  for (const auto& d : r.diag.warnings)
    if (d.key.find("baudrate") != std::string::npos) unknown = &d;
  REQUIRE(unknown);  // a typo never becomes a silent default
  CHECK(unknown->line == 10);
  // Bad values keep the safe defaults.
  CHECK(r.cfg.baud == 38'400);
  CHECK(r.cfg.mode == RobotLinkMode::ClosedLoop);
  CHECK(r.cfg.speed_override == Approx(0.25));
}

TEST_CASE("robot_link timing the line cannot meet is refused, with the wire time in the message") {
  const Read r = read_fixture("robot_link_bad_timing.toml");
  INFO(r.diag.to_string());
  const auto* period = find(r.diag.errors, "robot_link.period_ms");
  REQUIRE(period);
  CHECK(period->message.find("shorter than the wire time of one $J (17.1875 ms at 38400 baud)") != std::string::npos);
  const auto* reply = find(r.diag.errors, "robot_link.reply_timeout_ms");
  REQUIRE(reply);
  CHECK(reply->message.find("= 41.502") != std::string::npos);
  const auto* silence = find(r.diag.errors, "robot_link.silence_timeout_ms");
  REQUIRE(silence);
  CHECK(silence->message.find("heartbeat + reply timeout (120 ms)") != std::string::npos);

  const Read w = read_text("[robot_link]\nmode = \"open_loop\"\nheartbeat_ms = 0\n", "w.toml");
  CHECK(w.diag.ok());
  REQUIRE(w.diag.warnings.size() == 1);
  CHECK(w.diag.warnings[0].key == "robot_link.heartbeat_ms");
}
