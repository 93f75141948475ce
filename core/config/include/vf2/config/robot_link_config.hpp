#pragma once
// [robot_link]: how the controller talks to the DENSO controller over RS-232 (vf2 line protocol v1,
// drivers/denso/PROTOCOL.md). Plain data in SI units; read at init by read_robot_link().
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace vf2::config {

class Section;

enum class RobotLinkMode : std::uint8_t {
  OpenLoop,    // stream $J at a fixed period (thesis §4.5.3.1); $Q only as a heartbeat
  ClosedLoop,  // $J then $Q, wait for $S, re-seat the virtual robot (thesis §4.5.3.2)
};
enum class SerialBackend : std::uint8_t {
  Auto,           // termios for pseudo-terminals (/dev/pts/*, socat links), libserialport otherwise
  LibSerialPort,  // real UARTs and USB-serial adapters
  Termios,        // pseudo-terminals and socat-bridged links
};

struct RobotLinkConfig {
  std::string port = "/dev/ttyUSB0";
  SerialBackend backend = SerialBackend::Auto;
  std::uint32_t baud = 38'400;             // 9600, 19200, 38400, 57600 or 115200; RC5 option boards: ≤ 38400
  RobotLinkMode mode = RobotLinkMode::ClosedLoop;
  double period_s = 0.020;                 // open loop: $J period; closed loop: minimum cycle
  double response_time_s = 0.0027;         // controller response time (thesis §4.5.2: 2.7 ms)
  double reply_timeout_s = 0.0;            // 0 = derived: 1.5 × (wire time + response time) + 5 ms
  double silence_timeout_s = 0.25;         // no valid frame this long → unhealthy, hold
  double heartbeat_period_s = 0.1;         // open loop: $Q every this long to detect silence (0 = never)
  double speed_override = 0.25;            // fraction of the robot's maximum speed (teach pendant %)
  double reconnect_interval_s = 1.0;       // retry opening a lost port this often
  // The controller's joint convention against the model's (checked on site with `vf2ctl robot
  // check-model`): q_controller = joint_zero + joint_sign · q_model, per arm joint (rad, ±1).
  std::array<double, 6> joint_zero_rad{};
  std::array<double, 6> joint_sign{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

// The joint convention of [robot_link] applied: model joint → what the controller reads, and back.
[[nodiscard]] inline double controller_joint(const RobotLinkConfig& c, std::size_t j, double q_model) {
  return c.joint_zero_rad[j] + c.joint_sign[j] * q_model;
}
[[nodiscard]] inline double model_joint(const RobotLinkConfig& c, std::size_t j, double q_controller) {
  return c.joint_sign[j] * (q_controller - c.joint_zero_rad[j]);  // sign is ±1: its own inverse
}

// Wire time of one closed-loop exchange ($J + $Q out, $S back: 66 + 12 + 71 bytes at 10 bits each)
// plus the response time; and of one $J (66 bytes). Kept equal to vf2::hal::line's by a test.
inline constexpr std::uint32_t kClosedLoopExchangeBytes = 66 + 12 + 71;
inline constexpr std::uint32_t kJointCommandBytes = 66;
[[nodiscard]] double wire_time_s(std::uint32_t bytes, std::uint32_t baud);
// The reply timeout actually used (the configured one, or the derived one when 0).
[[nodiscard]] double effective_reply_timeout_s(const RobotLinkConfig& c);

// Reads the [robot_link] table. Every bad value is recorded in the section's diagnostics (file, line,
// key, value, what is allowed) and the default is kept for it.
[[nodiscard]] RobotLinkConfig read_robot_link(Section& s);

}  // namespace vf2::config
