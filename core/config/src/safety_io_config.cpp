#include "vf2/config/safety_io_config.hpp"

#include "vf2/config/descriptor_spec.hpp"
#include "vf2/config/reader.hpp"

namespace vf2::config {

namespace {
constexpr std::size_t kMaxInterfaceName = 15;  // IFNAMSIZ (16) minus the terminating NUL

bool valid_interface_name(const std::string& name) {
  if (name.empty() || name.size() > kMaxInterfaceName) return false;
  for (char c : name) {
    // Linux refuses '/', ':' and whitespace in interface names.
    if (c == '/' || c == ':' || c == ' ' || c == '\t' || c == '\n' || static_cast<unsigned char>(c) < 0x21 ||
        static_cast<unsigned char>(c) > 0x7E)
      return false;
  }
  return true;
}
}  // namespace

SafetyIoConfig read_safety_io(Section& s) {
  SafetyIoConfig c;
  const Range node_range{1, 127};
  const Range ms_range{1, 65535};  // CANopen heartbeat/event-timer objects are UNSIGNED16 ms

  c.interface = s.string({"interface", "", "SocketCAN interface of the safety-I/O bus (e.g. can0, vcan0), or fd:N: "
                                           "an inherited socketpair end carrying struct can_frame (a mock node in "
                                           "another process, `vf2hil mock-safety-node --fd N`)"},
                         c.interface);
  if (looks_like_fd_spec(c.interface)) {
    if (inherited_fd(c.interface) < 0) {
      s.error("interface", "fd:N needs a descriptor number N from " + std::to_string(kMinInheritedFd) + " to " +
                               std::to_string(kMaxInheritedFd),
              "\"" + c.interface + "\"");
      c.interface = SafetyIoConfig{}.interface;
    }
  } else if (!valid_interface_name(c.interface)) {
    s.error("interface", "not a Linux interface name: 1..15 printable characters without '/', ':' or spaces",
            "\"" + c.interface + "\"");
    c.interface = SafetyIoConfig{}.interface;
  }
  c.node_id = static_cast<std::uint8_t>(
      s.integer({"node_id", "", "CANopen node id of the safety-I/O node"}, c.node_id, node_range));
  c.controller_node_id = static_cast<std::uint8_t>(s.integer(
      {"controller_node_id", "", "node id of the controller's own heartbeat (0x700 + id)"}, c.controller_node_id,
      node_range));
  c.node_heartbeat_period_ms = s.integer(
      {"node_heartbeat_period_ms", "ms", "heartbeat producer period configured in the node (0x1017)"},
      c.node_heartbeat_period_ms, ms_range);
  c.node_heartbeat_timeout_ms = s.integer(
      {"node_heartbeat_timeout_ms", "ms", "heartbeat consumer timeout: no heartbeat this long reads as e-stop"},
      c.node_heartbeat_timeout_ms, ms_range);
  c.controller_heartbeat_period_ms = s.integer(
      {"controller_heartbeat_period_ms", "ms", "period of the controller's own heartbeat"},
      c.controller_heartbeat_period_ms, ms_range);
  c.tpdo_event_timer_ms = s.integer(
      {"tpdo_event_timer_ms", "ms", "TPDO1 event timer configured in the node (0x1800 sub 5)"},
      c.tpdo_event_timer_ms, ms_range);
  c.tpdo_stale_timeout_ms = s.integer(
      {"tpdo_stale_timeout_ms", "ms", "TPDO1 older than this reads as e-stop"}, c.tpdo_stale_timeout_ms,
      ms_range);
  c.rpdo_period_ms = s.integer({"rpdo_period_ms", "ms", "RPDO1 (outputs) is resent at least this often"},
                               c.rpdo_period_ms, ms_range);
  c.nmt_start_retry_ms = s.integer(
      {"nmt_start_retry_ms", "ms", "NMT start is resent this often while the node is not operational"},
      c.nmt_start_retry_ms, Range{10, 60000});
  c.category1_stop_ms = s.integer(
      {"category1_stop_ms", "ms", "after a latched stop, drive enable drops at the latest this long after it"},
      c.category1_stop_ms, Range{0, 10000});
  c.enable_switch_wired = s.boolean(
      {"enable_switch_wired", "",
       "the node's enable switch is a second dead-man, ANDed with the Falcon's grip button (false = not wired)"},
      c.enable_switch_wired);

  // Relations between keys: a consumer timeout not longer than the producer period would trip on
  // every healthy heartbeat's jitter; CiA 301 practice is timeout >= 1.5 x period.
  if (c.node_id == c.controller_node_id)
    s.error("controller_node_id", "must differ from node_id (" + std::to_string(c.node_id) + ")",
            std::to_string(c.controller_node_id));
  if (c.node_heartbeat_timeout_ms <= c.node_heartbeat_period_ms)
    s.error("node_heartbeat_timeout_ms",
            "must be longer than node_heartbeat_period_ms (" + std::to_string(c.node_heartbeat_period_ms) + " ms)",
            std::to_string(c.node_heartbeat_timeout_ms));
  else if (2 * c.node_heartbeat_timeout_ms < 3 * c.node_heartbeat_period_ms)
    s.warning("node_heartbeat_timeout_ms", "shorter than 1.5 x node_heartbeat_period_ms: jitter may trip it",
              std::to_string(c.node_heartbeat_timeout_ms));
  if (c.tpdo_stale_timeout_ms <= c.tpdo_event_timer_ms)
    s.error("tpdo_stale_timeout_ms",
            "must be longer than tpdo_event_timer_ms (" + std::to_string(c.tpdo_event_timer_ms) + " ms)",
            std::to_string(c.tpdo_stale_timeout_ms));
  s.finish();  // unknown keys (typos) are errors, never silent defaults
  return c;
}

}  // namespace vf2::config
