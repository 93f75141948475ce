// [falcon] configuration: defaults, every key read, and a bad-value fixture whose every error
// names file, line, key, value and what is allowed — with safe defaults kept for bad keys.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "vf2/config/falcon_config.hpp"
#include "vf2/config/reader.hpp"
#include "vf2/testing/read_file.hpp"

using namespace vf2::config;

namespace {
std::string slurp(const std::string& path) { return vf2::testing::read_text_file(path); }
struct Read {
  FalconConfig cfg;
  Diagnostics diag;
};
Read read_text(const std::string& text, const std::string& file) {
  Read r;
  auto table = parse_toml(text, file, r.diag);
  REQUIRE(table.has_value());
  Section top(&*table, "", file, &r.diag);
  Section falcon = top.sub({"falcon", "", "Novint Falcon"});
  r.cfg = read_falcon(falcon);
  top.finish();
  return r;
}
bool has_error(const Diagnostics& d, const std::string& text) {
  for (const auto& e : d.errors)
    if (format(e).find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("Falcon config: [falcon] absent: the defaults", "[falcon][config]") {
  const Read r = read_text("", "empty.toml");
  REQUIRE(r.diag.ok());
  REQUIRE(r.cfg.serial_number.empty());
  REQUIRE(r.cfg.firmware_path.empty());
  REQUIRE(r.cfg.homing.required);
  REQUIRE(r.cfg.io.lost_timeout_s == Approx(0.002));
  REQUIRE(r.cfg.io.handshake_attempts == 5);
  REQUIRE(r.cfg.io.load_attempts == 3);
  REQUIRE(r.cfg.io.chunk_bytes == 64);
  REQUIRE(r.cfg.io.max_counts_per_ms == 280);  // accepts 3 m/s over the workspace (needs 225)
  REQUIRE(r.cfg.max_force_xy_n == Approx(0.7 * 9.80665));
  REQUIRE(r.cfg.max_force_z_n == Approx(1.8 * 9.80665));
  // The struct's own defaults and the reader's agree.
  const FalconConfig d;
  REQUIRE(r.cfg.io.probe_timeout_s == Approx(d.io.probe_timeout_s));
  REQUIRE(r.cfg.io.echo_timeout_s == Approx(d.io.echo_timeout_s));
  REQUIRE(r.cfg.io.handshake_timeout_s == Approx(d.io.handshake_timeout_s));
  REQUIRE(r.cfg.velocity_cutoff_hz == Approx(d.velocity_cutoff_hz));
}

TEST_CASE("Falcon config: [falcon] every key is read, units converted at the edge", "[falcon][config]") {
  const Read r = read_text(slurp(std::string(VF2_FALCON_FIXTURES) + "/falcon_valid.toml"), "falcon_valid.toml");
  INFO(r.diag.to_string());
  REQUIRE(r.diag.ok());
  REQUIRE(r.cfg.serial_number == "FTE0ABCD");
  REQUIRE(r.cfg.firmware_path == "/etc/vf2/falcon_firmware.bin");
  REQUIRE_FALSE(r.cfg.homing.required);
  REQUIRE(r.cfg.io.lost_timeout_s == Approx(0.003));
  REQUIRE(r.cfg.io.probe_timeout_s == Approx(0.080));
  REQUIRE(r.cfg.io.handshake_timeout_s == Approx(0.150));
  REQUIRE(r.cfg.io.handshake_attempts == 7);
  REQUIRE(r.cfg.io.echo_timeout_s == Approx(0.250));
  REQUIRE(r.cfg.io.load_attempts == 2);
  REQUIRE(r.cfg.io.chunk_bytes == 32);
  REQUIRE(r.cfg.io.usb_read_timeout_ms == 2);
  REQUIRE(r.cfg.io.max_counts_per_ms == 100);
  REQUIRE(r.cfg.max_force_xy_n == Approx(0.5 * 9.80665));
  REQUIRE(r.cfg.max_force_z_n == Approx(1.5 * 9.80665));
  REQUIRE(r.cfg.velocity_cutoff_hz == Approx(30.0));
}

TEST_CASE("Falcon config: [falcon] bad values: each reported with line, key, value and what is allowed", "[falcon][config]") {
  const Read r = read_text(slurp(std::string(VF2_FALCON_FIXTURES) + "/falcon_bad_values.toml"),
                           "falcon_bad_values.toml");
  INFO(r.diag.to_string());
  REQUIRE_FALSE(r.diag.ok());
  REQUIRE(r.diag.errors.size() == 9);  // one per bad line of the fixture
  REQUIRE(has_error(r.diag, "falcon_bad_values.toml:11: key 'falcon.io.handshake_attempts' = 0: out of range; "
                            "allowed: [1, 50]"));
  REQUIRE(has_error(r.diag, "falcon_bad_values.toml:17: key 'falcon.force.max_z_kgf' = 9: out of range; "
                            "allowed: (0, 2.5] kgf"));
  REQUIRE(has_error(r.diag, "falcon_bad_values.toml:3"));
  REQUIRE(has_error(r.diag, "falcon.serial_number"));
  REQUIRE(has_error(r.diag, "expected a string"));
  REQUIRE(has_error(r.diag, "falcon.velocity_cutoff_hz"));
  REQUIRE(has_error(r.diag, "falcon.homing.required"));
  REQUIRE(has_error(r.diag, "expected true or false"));
  REQUIRE(has_error(r.diag, "falcon.io.lost_timeout_ms"));
  REQUIRE(has_error(r.diag, "falcon.io.handshake_attempts"));
  REQUIRE(has_error(r.diag, "falcon.io.chunk_bytes"));
  REQUIRE(has_error(r.diag, "expected an integer"));
  REQUIRE(has_error(r.diag, "falcon.io.load_attempt"));
  REQUIRE(has_error(r.diag, "unknown key"));
  REQUIRE(has_error(r.diag, "falcon.force.max_xy_kgf"));
  REQUIRE(has_error(r.diag, "falcon.force.max_z_kgf"));
  // Every error carries its source line.
  for (const auto& e : r.diag.errors) REQUIRE(e.line > 0);
  // Bad keys keep their safe defaults.
  REQUIRE(r.cfg.io.lost_timeout_s == Approx(0.002));
  REQUIRE(r.cfg.io.handshake_attempts == 5);
  REQUIRE(r.cfg.homing.required);
  REQUIRE(r.cfg.max_force_z_n == Approx(1.8 * 9.80665));
}

TEST_CASE("Falcon config: [falcon] schema documents every key with its unit", "[falcon][config]") {
  SchemaSink schema;
  Diagnostics scratch;
  Section s(nullptr, "falcon", "<schema>", &scratch, &schema);
  (void)read_falcon(s);
  auto find = [&](const std::string& path) -> const KeyDoc* {
    for (const auto& k : schema.keys)
      if (k.path == path) return &k;
    return nullptr;
  };
  for (const char* key : {"falcon.serial_number", "falcon.firmware_path", "falcon.homing.required",
                          "falcon.io.lost_timeout_ms", "falcon.io.probe_timeout_ms", "falcon.io.handshake_timeout_ms",
                          "falcon.io.handshake_attempts", "falcon.io.echo_timeout_ms", "falcon.io.load_attempts",
                          "falcon.io.chunk_bytes", "falcon.io.usb_read_timeout_ms", "falcon.io.max_counts_per_ms",
                          "falcon.force.max_xy_kgf", "falcon.force.max_z_kgf", "falcon.velocity_cutoff_hz"}) {
    INFO(key);
    REQUIRE(find(key) != nullptr);
    REQUIRE_FALSE(find(key)->doc.empty());
  }
  REQUIRE(find("falcon.io.lost_timeout_ms")->unit == "ms");
  REQUIRE(find("falcon.force.max_z_kgf")->unit == "kgf");
}

TEST_CASE("Falcon config: device = usb by default, fd:N an inherited descriptor, anything else refused",
          "[falcon][config]") {
  CHECK(read_text("", "empty.toml").cfg.device == "usb");
  const Read fd = read_text("[falcon]\ndevice = \"fd:5\"\n", "fd.toml");
  REQUIRE(fd.diag.ok());
  CHECK(fd.cfg.device == "fd:5");
  for (const char* bad : {"USB", "fd:1", "fd:99999", "mock", ""}) {
    INFO(bad);
    const Read r = read_text(std::string("[falcon]\ndevice = \"") + bad + "\"\n", "bad.toml");
    CHECK(has_error(r.diag, "expected usb or fd:N with a descriptor number N from 3 to 1023"));
    CHECK(r.cfg.device == "usb");
  }
}
