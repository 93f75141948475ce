#pragma once
// Safety I/O as the runtime sees it: the e-stop chain, the enable switch and the health of the
// link that carries them (inputs), the drive-enable and blast-valve-enable relays (outputs).
//
// Fail-safe by construction: every input starts in its unsafe value, and anything the
// implementation cannot vouch for (no heartbeat, stale inputs, bus-off, an error frame, a
// malformed frame, a node not operational) reads as e-stop. An e-stop latches a category 1 stop
// (IEC 60204-1): the runtime brings the robot to a controlled stop, the blast valve closes at
// once and drive enable drops at the latest after the configured stop time; only reset_latch(),
// a deliberate operator action, clears it, and only when every cause is gone. The hardwired
// e-stop chain stops the robot on its own (category 0); this path never replaces it.
//
// Lifecycle after ros2_control: configure → activate → poll/read/write … → deactivate.
// poll(now) is non-blocking and bounded; call it from the safety-I/O thread every tick.
#include <cstdint>

#include "vf2/hal/canopen.hpp"
#include "vf2/hal/clock.hpp"

namespace vf2::hal {

// Why the inputs read as e-stop (bit set = cause present now or, for latched-only causes,
// seen since the last reset).
enum EstopCause : std::uint32_t {
  kCauseNone = 0,
  kCauseNotActive = 1u << 0,         // not activated (or deactivated)
  kCauseEstopPressed = 1u << 1,      // TPDO1 bit 0 = 0: chain pressed or broken
  kCauseNoHeartbeat = 1u << 2,       // no node heartbeat yet, or none within the consumer timeout
  kCauseNodeNotOperational = 1u << 3,// the node reports boot-up, pre-operational or stopped
  kCauseNoInputs = 1u << 4,          // no TPDO1 received yet
  kCauseInputsStale = 1u << 5,       // TPDO1 older than the staleness timeout
  kCauseBusOff = 1u << 6,            // our CAN controller is bus-off
  kCauseErrorFrame = 1u << 7,        // an error frame was received (latched only)
  kCauseMalformedFrame = 1u << 8,    // a frame on the node's COB-IDs failed validation (latched only)
  kCauseEmergency = 1u << 9,         // the node reported an EMCY with a non-zero code, not yet reset
  kCauseChannelFault = 1u << 10,     // the channel failed (closed, disconnected, OS error)
};
// Names of the set bits, e.g. "e-stop pressed, inputs stale"; writes at most `size` bytes.
const char* describe_causes(std::uint32_t causes, char* buf, std::size_t size);

struct SafetyInputs {
  Nanoseconds stamp = 0;                 // `now` of the poll that produced this snapshot
  bool estop_chain_healthy = false;      // TPDO1 bit 0, false unless fresh and healthy
  bool enable_switch = false;            // TPDO1 bit 1, false unless fresh
  bool node_heartbeat_healthy = false;   // heartbeat within the consumer timeout and operational
  bool inputs_stale = true;              // no fresh TPDO1
  bool bus_fault = false;                // bus-off now, or an error frame since the last reset
  CanBusState bus_state = CanBusState::ErrorActive;
  canopen::NmtState node_state = canopen::NmtState::BootUp;

  bool estop = true;                     // the conclusion: any live cause
  bool stop_latched = true;              // category 1 stop latched until reset_latch()
  std::uint32_t causes = kCauseNotActive;         // live causes now
  std::uint32_t latched_causes = kCauseNotActive; // every cause seen since the last reset

  bool has_emcy = false;                 // an EMCY was received since activation
  canopen::Emergency last_emcy{};
  Nanoseconds last_emcy_stamp = 0;
  std::uint32_t emcy_count = 0;
  // The most recent EMCY with a non-zero code: what went wrong, kept when a reset (0x0000) follows.
  canopen::Emergency last_emcy_error{};
};

struct SafetyOutputRequest {
  bool drive_enable = false;
  bool blast_valve_enable = false;
};

enum class SafetyIoStatus : std::uint8_t {
  Ok = 0,
  NotConfigured,   // configure() not called or failed
  NotActive,       // activate() not called, or deactivated
  ChannelError,    // the CAN channel failed; last_error() says how
  ResetRefused,    // reset_latch() while a cause is still present
  InvalidConfig,   // configuration values out of range; last_error() names them
};
[[nodiscard]] constexpr const char* to_string(SafetyIoStatus s) {
  switch (s) {
    case SafetyIoStatus::Ok: return "ok";
    case SafetyIoStatus::NotConfigured: return "not configured";
    case SafetyIoStatus::NotActive: return "not active";
    case SafetyIoStatus::ChannelError: return "channel error";
    case SafetyIoStatus::ResetRefused: return "reset refused: a stop cause is still present";
    case SafetyIoStatus::InvalidConfig: return "invalid configuration";
  }
  return "unknown";
}

class SafetyIo {
 public:
  virtual ~SafetyIo() = default;

  virtual SafetyIoStatus configure() = 0;
  virtual SafetyIoStatus activate(Nanoseconds now) = 0;
  // Drops every output (sends them off once more) and stops polling; inputs read as e-stop.
  virtual SafetyIoStatus deactivate(Nanoseconds now) = 0;

  // Drains received frames, checks every timeout against `now`, sends what is due
  // (heartbeat, outputs, NMT retries). Bounded work per call.
  virtual SafetyIoStatus poll(Nanoseconds now) = 0;
  [[nodiscard]] virtual const SafetyInputs& inputs() const = 0;

  // What the runtime wants; the implementation may force outputs off (latched stop).
  virtual SafetyIoStatus set_outputs(const SafetyOutputRequest& request) = 0;
  // What is actually being commanded to the node now.
  [[nodiscard]] virtual canopen::DigitalOutputs commanded_outputs() const = 0;

  // Operator reset of a latched stop; refused while any cause is present.
  virtual SafetyIoStatus reset_latch(Nanoseconds now) = 0;

  [[nodiscard]] virtual const char* last_error() const = 0;
};

}  // namespace vf2::hal
