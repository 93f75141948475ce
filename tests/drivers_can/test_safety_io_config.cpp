// [safety_io] configuration: defaults, a good fixture, and a bad-value fixture where every error
// names its file, line, key, the value and what is allowed.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "vf2/config/descriptor_spec.hpp"
#include "vf2/config/reader.hpp"
#include "vf2/config/safety_io_config.hpp"

using namespace vf2::config;

namespace {
std::string read_fixture(const std::string& name) {
  std::ifstream in(std::string(VF2_CAN_FIXTURES_DIR) + "/" + name);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Loaded {
  SafetyIoConfig config;
  Diagnostics diag;
};

Loaded load(const std::string& text, const std::string& file) {
  Loaded l;
  auto table = parse_toml(text, file, l.diag);
  REQUIRE(table);
  const toml::table* section = (*table)["safety_io"].as_table();
  Section s(section, "safety_io", file, &l.diag);
  l.config = read_safety_io(s);
  return l;
}

const Diagnostic* find(const Diagnostics& d, const std::string& key) {
  for (const auto& e : d.errors)
    if (e.key == key) return &e;
  return nullptr;
}
}  // namespace

TEST_CASE("[safety_io] defaults: 10 ms heartbeat, 30 ms consumer timeout, node 16", "[config][safety-io]") {
  const Loaded l = load("", "empty.toml");
  CHECK(l.diag.ok());
  const SafetyIoConfig& c = l.config;
  CHECK(c.interface == "can0");
  CHECK(c.node_id == 16);
  CHECK(c.controller_node_id == 1);
  CHECK(c.node_heartbeat_period_ms == 10);
  CHECK(c.node_heartbeat_timeout_ms == 30);
  CHECK(c.controller_heartbeat_period_ms == 10);
  CHECK(c.tpdo_event_timer_ms == 10);
  CHECK(c.tpdo_stale_timeout_ms == 30);
  CHECK(c.rpdo_period_ms == 10);
  CHECK(c.nmt_start_retry_ms == 100);
  CHECK(c.category1_stop_ms == 1200);
}

TEST_CASE("[safety_io] good fixture is read exactly", "[config][safety-io]") {
  const Loaded l = load(read_fixture("safety_io_good.toml"), "safety_io_good.toml");
  INFO(l.diag.to_string());
  REQUIRE(l.diag.ok());
  CHECK(l.diag.warnings.empty());
  CHECK(l.config.interface == "vcan0");
  CHECK(l.config.node_id == 42);
  CHECK(l.config.controller_node_id == 2);
  CHECK(l.config.node_heartbeat_period_ms == 20);
  CHECK(l.config.node_heartbeat_timeout_ms == 50);
  CHECK(l.config.tpdo_stale_timeout_ms == 45);
  CHECK(l.config.category1_stop_ms == 800);
}

TEST_CASE("[safety_io] bad-value fixture: every bad key reported with line, value and what is allowed",
          "[config][safety-io]") {
  const Loaded l = load(read_fixture("safety_io_bad.toml"), "safety_io_bad.toml");
  INFO(l.diag.to_string());
  CHECK_FALSE(l.diag.ok());

  const Diagnostic* iface = find(l.diag, "safety_io.interface");
  REQUIRE(iface);
  CHECK(iface->line == 3);
  CHECK(iface->message.find("1..15 printable characters") != std::string::npos);
  CHECK(iface->value == "\"can0/../../etc\"");

  const Diagnostic* node = find(l.diag, "safety_io.node_id");
  REQUIRE(node);
  CHECK(node->line == 4);
  CHECK(node->value == "128");
  CHECK(node->message.find("[1, 127]") != std::string::npos);

  const Diagnostic* ctl = find(l.diag, "safety_io.controller_node_id");
  REQUIRE(ctl);
  CHECK(ctl->line == 5);
  CHECK(ctl->message.find("expected an integer") != std::string::npos);

  const Diagnostic* timeout = find(l.diag, "safety_io.node_heartbeat_timeout_ms");
  REQUIRE(timeout);
  CHECK(timeout->line == 7);
  CHECK(timeout->message.find("must be longer than node_heartbeat_period_ms (10 ms)") != std::string::npos);

  const Diagnostic* event = find(l.diag, "safety_io.tpdo_event_timer_ms");
  REQUIRE(event);
  CHECK(event->line == 8);
  CHECK(event->value == "0");

  const Diagnostic* stop = find(l.diag, "safety_io.category1_stop_ms");
  REQUIRE(stop);
  CHECK(stop->message.find("[0, 10000]") != std::string::npos);

  const Diagnostic* typo = find(l.diag, "safety_io.heartbeat_timout_ms");
  REQUIRE(typo);  // a typo is an unknown key, never a silent default
  CHECK(typo->line == 10);

  // The bad values were not taken: the defaults stand in (the caller refuses to run anyway).
  CHECK(l.config.node_id == 16);
  CHECK(l.config.interface == "can0");
  CHECK(l.config.tpdo_event_timer_ms == 10);
}

TEST_CASE("[safety_io] node_id equal to controller_node_id is refused", "[config][safety-io]") {
  const Loaded l = load("[safety_io]\nnode_id = 7\ncontroller_node_id = 7\n", "same.toml");
  const Diagnostic* d = find(l.diag, "safety_io.controller_node_id");
  REQUIRE(d);
  CHECK(d->message.find("must differ from node_id (7)") != std::string::npos);
  CHECK(d->line == 3);
}

TEST_CASE("[safety_io] a consumer timeout under 1.5 periods is a warning", "[config][safety-io]") {
  const Loaded l = load("[safety_io]\nnode_heartbeat_period_ms = 20\nnode_heartbeat_timeout_ms = 25\n", "w.toml");
  CHECK(l.diag.ok());
  REQUIRE(l.diag.warnings.size() == 1);
  CHECK(l.diag.warnings[0].key == "safety_io.node_heartbeat_timeout_ms");
}

TEST_CASE("[safety_io] every key is documented with its unit for the reference document", "[config][safety-io]") {
  Diagnostics diag;
  SchemaSink schema;
  Section s(nullptr, "safety_io", "schema", &diag, &schema);
  (void)read_safety_io(s);
  CHECK(diag.ok());
  const char* keys[] = {"interface", "node_id", "controller_node_id", "node_heartbeat_period_ms",
                        "node_heartbeat_timeout_ms", "controller_heartbeat_period_ms", "tpdo_event_timer_ms",
                        "tpdo_stale_timeout_ms", "rpdo_period_ms", "nmt_start_retry_ms", "category1_stop_ms",
                        "enable_switch_wired"};
  REQUIRE(schema.keys.size() == std::size(keys));
  for (const char* k : keys) {
    const std::string path = std::string("safety_io.") + k;
    const KeyDoc* found = nullptr;
    for (const auto& d : schema.keys)
      if (d.path == path) found = &d;
    INFO(path);
    REQUIRE(found);
    CHECK_FALSE(found->doc.empty());
    CHECK_FALSE(found->default_value.empty());  // nothing is required: the defaults are the CANopen ones
    if (path.size() > 3 && path.substr(path.size() - 3) == "_ms") CHECK(found->unit == "ms");
  }
}

TEST_CASE("[safety_io] interface = \"fd:N\": an inherited descriptor (3..1023), a bad N refused with the range",
          "[config][safety-io]") {
  const Loaded ok = load("[safety_io]\ninterface = \"fd:4\"\n", "fd.toml");
  REQUIRE(ok.diag.ok());
  CHECK(ok.config.interface == "fd:4");
  CHECK(vf2::config::inherited_fd(ok.config.interface) == 4);
  for (const char* bad : {"fd:", "fd:2", "fd:1024", "fd:4x", "fd:-3"}) {
    INFO(bad);
    const Loaded l = load(std::string("[safety_io]\ninterface = \"") + bad + "\"\n", "fd_bad.toml");
    const Diagnostic* d = find(l.diag, "safety_io.interface");
    REQUIRE(d);
    CHECK(d->message.find("fd:N needs a descriptor number N from 3 to 1023") != std::string::npos);
    CHECK(l.config.interface == "can0");  // the safe default kept
  }
  // Not a descriptor and not an interface name: the interface-name message, as before.
  const Loaded l = load("[safety_io]\ninterface = \"can:0\"\n", "colon.toml");
  const Diagnostic* d = find(l.diag, "safety_io.interface");
  REQUIRE(d);
  CHECK(d->message.find("not a Linux interface name") != std::string::npos);
}
