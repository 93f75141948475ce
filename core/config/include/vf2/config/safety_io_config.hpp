#pragma once
// [safety_io]: the CANopen safety-I/O node and the controller's side of the link.
//
// Times are integer milliseconds, the unit CANopen itself uses for heartbeat producer/consumer
// times (objects 0x1017/0x1016) and the PDO event timer (0x1800 sub 5), so the numbers here are
// the numbers written into the node. The driver converts them to nanoseconds once, at configure.
// This header is free of toml++ so drivers can use the struct without the reader.
#include <cstdint>
#include <string>

namespace vf2::config {

class Section;

struct SafetyIoConfig {
  std::string interface = "can0";            // SocketCAN interface name (IFNAMSIZ - 1 = 15 chars max), or fd:N
  std::uint8_t node_id = 16;                 // the safety-I/O node, 1..127
  std::uint8_t controller_node_id = 1;       // our own heartbeat's node id, 1..127, != node_id
  std::int64_t node_heartbeat_period_ms = 10;    // the node's producer period (expected)
  std::int64_t node_heartbeat_timeout_ms = 30;   // our consumer timeout: > period
  std::int64_t controller_heartbeat_period_ms = 10;  // our producer period
  std::int64_t tpdo_event_timer_ms = 10;     // the node's TPDO1 event timer (expected period)
  std::int64_t tpdo_stale_timeout_ms = 30;   // TPDO1 older than this reads as e-stop: > event timer
  std::int64_t rpdo_period_ms = 10;          // we resend RPDO1 at least this often (and on change)
  std::int64_t nmt_start_retry_ms = 100;     // resend NMT start while the node is not operational
  // Drive enable drops at the latest this long after a stop latched. A backstop behind the
  // supervisor's own Stopping timeout (SupervisorConfig::stop_timeout_s, 1.0 s): longer than it, so
  // the supervisor ends a normal category 1 stop itself and this only acts if it does not.
  std::int64_t category1_stop_ms = 1200;
  // The node's enable-switch input (TPDO1 bit 1) is a second dead-man, ANDed with the Falcon's grip
  // button. true (the default, the safe choice): nothing arms unless it is held; false: not wired.
  bool enable_switch_wired = true;
};

// Reads [safety_io]; every bad value is recorded in the section's diagnostics (file, line, key,
// value, what is allowed) and the default is kept, so the result is always usable but the caller
// must refuse to run when diagnostics are not ok(). Calls s.finish() (unknown keys are reported).
[[nodiscard]] SafetyIoConfig read_safety_io(Section& s);

}  // namespace vf2::config
