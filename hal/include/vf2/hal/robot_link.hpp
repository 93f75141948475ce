#pragma once
// The robot-arm link as the runtime sees it (DESIGN §3: it runs beside the control loop at the serial
// rate, takes the newest joint command, sends it and, in closed loop, hands the measured joints back
// so the runtime re-seats the virtual robot on them — thesis §4.5.3.2).
//
// Lifecycle after ros2_control: construct (configured) → activate(now) → { set_target, poll(now),
// feedback } … → deactivate(now). Non-blocking: poll(now) does whatever I/O is due at `now` and
// returns, so one implementation runs under the lockstep clock and in its own real-time thread.
// SI units (rad) on this interface; the wire's degrees stay inside the driver.
#include <array>
#include <cstddef>
#include <cstdint>

#include "vf2/hal/clock.hpp"

namespace vf2::hal {

inline constexpr std::size_t kArmJoints = 6;  // J1–J6 of the arm; J7 (the blast stream) is not on the link
using ArmJoints = std::array<double, kArmJoints>;  // rad

enum class LinkResult : std::uint8_t {
  Ok = 0,
  NotActive,        // call needs activate() first
  OpenFailed,       // the byte stream could not be opened (see the driver's detail)
  InvalidArgument,  // NaN/Inf target, override outside (0, 1]
  OutOfRange,       // target beyond what the wire can carry (|q| > 360°)
};
[[nodiscard]] constexpr const char* to_string(LinkResult r) {
  switch (r) {
    case LinkResult::Ok: return "ok";
    case LinkResult::NotActive: return "link not active";
    case LinkResult::OpenFailed: return "could not open the port";
    case LinkResult::InvalidArgument: return "invalid argument";
    case LinkResult::OutOfRange: return "target out of range";
  }
  return "unknown";
}

// Why a link is not healthy. The runtime holds the robot (and the virtual robot) while unhealthy.
enum class LinkHealth : std::uint8_t {
  Healthy = 0,
  Inactive,      // not activated
  Disconnected,  // the byte stream reported a disconnect or an I/O error; reconnecting
  Silent,        // no valid frame from the robot within the silence timeout
  RobotError,    // the controller reported an error ($E or the error flag) / e-stop
};
[[nodiscard]] constexpr const char* to_string(LinkHealth h) {
  switch (h) {
    case LinkHealth::Healthy: return "healthy";
    case LinkHealth::Inactive: return "inactive";
    case LinkHealth::Disconnected: return "disconnected";
    case LinkHealth::Silent: return "silent";
    case LinkHealth::RobotError: return "robot error";
  }
  return "unknown";
}

// Status flags reported by the robot, decoded.
struct RobotStatus {
  bool servo_on = false;
  bool estop = false;
  bool moving = false;
  bool error = false;
  bool holding = false;
  bool buffer_full = false;
};

// The newest measured state from the robot.
struct RobotFeedback {
  ArmJoints q{};                  // rad, measured by the controller
  RobotStatus status{};
  Nanoseconds received_at = 0;    // when the reply was complete on the host
  Nanoseconds cycle_time = 0;     // request sent → reply complete, for this exchange
  std::uint32_t seq = 0;          // sequence number of the request it answers
  std::uint64_t count = 0;        // increments with every new feedback (0 = none yet)
};

struct RobotLinkCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t frames_received = 0;   // valid frames
  std::uint64_t bytes_received = 0;
  std::uint64_t checksum_errors = 0;
  std::uint64_t malformed_frames = 0;  // every other parse error, truncated and overlong lines
  std::uint64_t garbage_bytes = 0;     // bytes outside any frame
  std::uint64_t reply_timeouts = 0;    // a $Q that got no $S in time (a lost reply)
  std::uint64_t stale_replies = 0;     // a $S answering an older request than the one outstanding
  std::uint64_t unexpected_frames = 0; // valid frames the host does not expect (e.g. a $J from the robot)
  std::uint64_t robot_errors = 0;      // $E frames received
  std::uint64_t send_overruns = 0;     // a period came while the previous frame was still being written
  std::uint64_t disconnects = 0;
  std::uint64_t reconnects = 0;
};

class RobotLink {
 public:
  virtual ~RobotLink() = default;
  RobotLink() = default;
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  // Opens the transport, sends the speed override, starts the exchange cycle.
  virtual LinkResult activate(Nanoseconds now) = 0;
  // Sends a hold and closes the transport.
  virtual void deactivate(Nanoseconds now) = 0;
  [[nodiscard]] virtual bool active() const = 0;

  // The newest joint target (rad); the link sends the newest one at its next slot. Refused (and the
  // previous target kept) for NaN/Inf or values the wire cannot carry.
  virtual LinkResult set_target(const ArmJoints& q) = 0;
  // Does the I/O due at `now`. Never blocks.
  virtual void poll(Nanoseconds now) = 0;

  // Hold: the robot is told to stop and no target is sent until resume(). The link also holds by
  // itself when it goes unhealthy; that hold is latched until the runtime resumes (after re-seating).
  virtual void hold(Nanoseconds now) = 0;
  virtual void resume(Nanoseconds now) = 0;
  [[nodiscard]] virtual bool holding() const = 0;

  // Robot speed override as a fraction (0, 1] (the teach pendant's speed %, thesis §4.5.3).
  virtual LinkResult set_speed_override(double fraction) = 0;

  [[nodiscard]] virtual LinkHealth health(Nanoseconds now) const = 0;
  [[nodiscard]] virtual const RobotFeedback& feedback() const = 0;
  [[nodiscard]] virtual const RobotLinkCounters& counters() const = 0;
  // The last controller error code reported ($E), 0 if none since activate().
  [[nodiscard]] virtual std::uint32_t last_robot_error() const = 0;
};

}  // namespace vf2::hal
