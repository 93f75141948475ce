#pragma once
// The haptic device as the runtime sees it (Falcon today; a 6-DOF device such as a Phantom Omni
// must fit too). Lifecycle after ros2_control: configure → activate → read/write … → deactivate.
// Every call is non-blocking and takes `now` (monotonic ns), so the same driver runs under the
// sim board's lockstep clock and in real time. A call that needs several ticks (firmware load)
// returns Pending and is called again on the next tick. Errors are return values; last_error()
// gives the human message.
//
// Units and frames: positions in metres, velocities in m/s, forces in newtons, torques in N·m,
// all in the device frame each driver documents (the Falcon's: drivers/falcon/README.md).
#include <cstdint>

#include "vf2/core/types.hpp"
#include "vf2/hal/clock.hpp"

namespace vf2::hal {

enum class HapticResult : std::uint8_t {
  Ok = 0,
  Pending,             // still working (configure: loading firmware, probing); call again
  WrongState,          // call not allowed in the current lifecycle state
  DeviceNotFound,      // nothing matching the configuration on the bus
  FirmwareMissing,     // firmware must be loaded but no image is configured / readable
  FirmwareLoadFailed,  // the loader gave up after its retries (see last_error())
  DeviceLost,          // no valid data within the lost-device timeout, or unplugged
  IoError,             // transport error
  InvalidCommand,      // NaN/Inf or otherwise unusable command: refused, zero force sent
};
[[nodiscard]] const char* to_string(HapticResult r);

enum class HapticState : std::uint8_t {
  Unconfigured = 0,  // constructed, or after a fault was cleared by deactivate()
  Configuring,       // configure() returned Pending
  Inactive,          // configured: talking to the device, zero force
  Active,            // read/write with forces
  Fault,             // lost or failed: deactivate(), then configure() again
};
[[nodiscard]] const char* to_string(HapticState s);

// What a device can do. A 3-DOF device has has_orientation = has_torque = false.
struct HapticCapabilities {
  bool has_velocity = false;     // sample.velocity is an estimate the driver maintains
  bool has_orientation = false;  // sample.orientation is measured
  bool has_torque = false;       // command.torque is rendered
  std::uint8_t button_count = 0;
  bool needs_homing = false;
  Vec3 max_force_n = Vec3::Zero();   // per-axis capacity in the device frame
  Vec3 max_torque_nm = Vec3::Zero();
  Vec3 workspace_min_m = Vec3::Zero();  // axis-aligned box known to be reachable
  Vec3 workspace_max_m = Vec3::Zero();
  double nominal_rate_hz = 1000.0;
};

struct HapticHealth {
  bool connected = false;
  std::uint64_t packets_received = 0;  // valid packets decoded
  std::uint64_t bad_packets = 0;       // framed but malformed, or broken frames
  std::uint64_t discarded_bytes = 0;   // bytes outside any frame (garbage)
  std::uint64_t late_reads = 0;        // read() calls that found no new packet
  std::uint64_t saturated_writes = 0;  // commands scaled down to the actuator limit
  std::uint64_t kinematics_failures = 0;
  Nanoseconds last_valid_ns = 0;       // time of the newest valid packet
};

struct HapticSample {
  Nanoseconds stamp_ns = 0;  // `now` of the read that produced the newest data
  bool fresh = false;        // a new packet arrived in this read (false: the last value, held)
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();  // valid when capabilities().has_velocity
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // when has_orientation
  Vec3 angular_velocity_rps = Vec3::Zero();                         // when has_orientation
  std::uint32_t buttons = 0;  // bit i = button i pressed
  bool homed = false;         // position is absolute (devices without homing: always true)
  HapticHealth health;
};

struct HapticCommand {
  Vec3 force_n = Vec3::Zero();    // device frame
  Vec3 torque_nm = Vec3::Zero();  // ignored unless capabilities().has_torque
};

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  [[nodiscard]] virtual HapticCapabilities capabilities() const = 0;
  [[nodiscard]] virtual HapticState state() const = 0;
  // Opens the device and brings it to a known state (firmware, zero force). Pending until done.
  virtual HapticResult configure(Nanoseconds now) = 0;
  // Allows forces (homing first where the device needs it).
  virtual HapticResult activate(Nanoseconds now) = 0;
  // Collects what arrived since the last read. Ok with sample.fresh == false for a late packet;
  // DeviceLost once nothing valid arrived within the lost-device timeout.
  virtual HapticResult read(Nanoseconds now, HapticSample& out) = 0;
  // Sends one command (zero force until active and homed).
  virtual HapticResult write(Nanoseconds now, const HapticCommand& command) = 0;
  // Zero force; back to Inactive (or Unconfigured from Fault).
  virtual HapticResult deactivate(Nanoseconds now) = 0;
  [[nodiscard]] virtual const char* last_error() const = 0;
};

inline const char* to_string(HapticResult r) {
  switch (r) {
    case HapticResult::Ok: return "ok";
    case HapticResult::Pending: return "pending";
    case HapticResult::WrongState: return "call not allowed in this state";
    case HapticResult::DeviceNotFound: return "device not found";
    case HapticResult::FirmwareMissing: return "firmware image missing";
    case HapticResult::FirmwareLoadFailed: return "firmware load failed";
    case HapticResult::DeviceLost: return "device lost";
    case HapticResult::IoError: return "I/O error";
    case HapticResult::InvalidCommand: return "invalid command";
  }
  return "unknown";
}

inline const char* to_string(HapticState s) {
  switch (s) {
    case HapticState::Unconfigured: return "unconfigured";
    case HapticState::Configuring: return "configuring";
    case HapticState::Inactive: return "inactive";
    case HapticState::Active: return "active";
    case HapticState::Fault: return "fault";
  }
  return "unknown";
}

}  // namespace vf2::hal
