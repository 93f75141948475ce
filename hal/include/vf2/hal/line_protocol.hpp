#pragma once
// The vf2 line protocol v1.1: ASCII frames between the host and the program running on the DENSO robot
// controller (drivers/denso/PROTOCOL.md is the specification; this is its codec).
//
//   frame   = '$' type { ',' field } '*' HH CR        HH = XOR of every byte between '$' and '*',
//                                                     two upper-case hex digits
//   host → robot   $J,sssss,±ddd.ddd×6   joint target (degrees)        66 bytes with CR
//                  $Q,sssss              state request                 12 bytes
//                  $H,sssss              hold                          12 bytes
//                  $V,sssss,ppp          speed override, percent 1–100 16 bytes
//   robot → host   $S,sssss,±ddd.ddd×6,ffff  measured joints + flags   71 bytes
//                  $E,sssss,cccccccc     controller error code         21 bytes
//                  $A,sssss              acknowledge ($H, $V)          12 bytes
//   v1.1 (commissioning, never sent by the real-time link; a v1 robot program drops it unanswered):
//   host → robot   $P,sssss              flange pose request           12 bytes
//   robot → host   $C,sssss,±dddd.ddd×3,±ddd.ddd×3   the controller's own flange pose (CURPOS):
//                                        x y z in mm, RX RY RZ in degrees               69 bytes
//
// Pure and allocation-free: format_* write into a caller's buffer, parse_frame reads a span, the
// LineAssembler splits a byte stream into lines inside a fixed array. Joint values travel as integer
// millidegrees (the wire's resolution) so that a parse→format round trip is exact.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "vf2/core/types.hpp"
#include "vf2/hal/clock.hpp"

namespace vf2::hal::line {

inline constexpr std::size_t kArmJoints = 6;
using JointsMilliDeg = std::array<std::int32_t, kArmJoints>;

// Exact frame sizes, CR included (see the table above).
inline constexpr std::size_t kJointFrameBytes = 66;
inline constexpr std::size_t kQueryFrameBytes = 12;
inline constexpr std::size_t kHoldFrameBytes = 12;
inline constexpr std::size_t kSpeedFrameBytes = 16;
inline constexpr std::size_t kStateFrameBytes = 71;
inline constexpr std::size_t kErrorFrameBytes = 21;
inline constexpr std::size_t kAckFrameBytes = 12;
inline constexpr std::size_t kPoseRequestFrameBytes = 12;
inline constexpr std::size_t kPoseFrameBytes = 69;
inline constexpr std::size_t kMaxFrameBytes = kStateFrameBytes;
// A line longer than this cannot be a frame: the assembler drops it as garbage.
inline constexpr std::size_t kMaxLineBytes = 96;

inline constexpr std::uint32_t kMaxSequence = 99'999;          // 5 decimal digits, then wraps to 0
inline constexpr std::int32_t kMaxAbsJointMilliDeg = 360'000;  // protocol range ±360.000°
inline constexpr int kMinSpeedPercent = 1;
inline constexpr int kMaxSpeedPercent = 100;
inline constexpr std::int32_t kMaxAbsPositionMicron = 9'999'999;  // ±9999.999 mm on the wire
inline constexpr std::int32_t kMaxAbsRotationMilliDeg = 180'000;  // ±180.000°

// Status flags of $S (4 hex digits). Bits not listed are reserved: sent as 0, ignored on receipt.
namespace flag {
inline constexpr std::uint16_t kServoOn = 0x0001;
inline constexpr std::uint16_t kEStop = 0x0002;     // emergency stop active on the controller
inline constexpr std::uint16_t kMoving = 0x0004;
inline constexpr std::uint16_t kError = 0x0008;     // controller in an error state (see the last $E)
inline constexpr std::uint16_t kHolding = 0x0010;   // stopped by $H or by the robot program's watchdog
inline constexpr std::uint16_t kBufferFull = 0x0020;  // command buffer full: newest target replaced the last
}  // namespace flag

// Error codes the vf2 robot program itself reports in $E (DENSO's own codes, e.g. 0x84204051
// "J1 command speed limit over", are passed through unchanged; the 0x0F00xxxx range is not used by DENSO).
namespace robot_code {
inline constexpr std::uint32_t kTargetOutOfRange = 0x0F000001;  // a $J target outside the joint range
inline constexpr std::uint32_t kWatchdogHold = 0x0F000002;      // no frame for the watchdog time: held
inline constexpr std::uint32_t kJ1SpeedLimitOver = 0x84204051;  // DENSO: J1 command speed limit over
}  // namespace robot_code

enum class FrameType : std::uint8_t { Joint, Query, Hold, Speed, State, Error, Ack, PoseRequest, Pose };
[[nodiscard]] constexpr char type_letter(FrameType t) {
  switch (t) {
    case FrameType::Joint: return 'J';
    case FrameType::Query: return 'Q';
    case FrameType::Hold: return 'H';
    case FrameType::Speed: return 'V';
    case FrameType::State: return 'S';
    case FrameType::Error: return 'E';
    case FrameType::Ack: return 'A';
    case FrameType::PoseRequest: return 'P';
    case FrameType::Pose: return 'C';
  }
  return '?';
}
[[nodiscard]] constexpr std::size_t frame_bytes(FrameType t) {
  switch (t) {
    case FrameType::Joint: return kJointFrameBytes;
    case FrameType::Query: return kQueryFrameBytes;
    case FrameType::Hold: return kHoldFrameBytes;
    case FrameType::Speed: return kSpeedFrameBytes;
    case FrameType::State: return kStateFrameBytes;
    case FrameType::Error: return kErrorFrameBytes;
    case FrameType::Ack: return kAckFrameBytes;
    case FrameType::PoseRequest: return kPoseRequestFrameBytes;
    case FrameType::Pose: return kPoseFrameBytes;
  }
  return 0;
}

// Every way a line can fail to be a frame. Checked in this order: Empty, MissingStart, MissingCR,
// NonAscii, UnknownType, WrongLength, MissingChecksum, BadChecksumDigits, BadChecksum, BadSeparator,
// BadSequence, BadJoint, JointOutOfRange, BadSpeed, BadFlags, BadCode, BadPose — so a frame damaged in
// transit is reported as a checksum error, not as whatever its damaged field happens to look like.
enum class ParseError : std::uint8_t {
  Ok = 0,
  Empty,              // zero bytes
  MissingStart,       // first byte is not '$'
  MissingCR,          // last byte is not CR (includes LF-terminated lines)
  NonAscii,           // a byte outside printable ASCII 0x20–0x7E before the CR
  UnknownType,        // type letter not one of J Q H V S E A P C
  WrongLength,        // length differs from the fixed length of that type
  MissingChecksum,    // no '*' three bytes before the end
  BadChecksumDigits,  // checksum not two upper-case hex digits
  BadChecksum,        // XOR does not match
  BadSeparator,       // a ',' missing where the layout needs one
  BadSequence,        // sequence not exactly 5 decimal digits
  BadJoint,           // joint not ±ddd.ddd
  JointOutOfRange,    // |joint| > 360.000°
  BadSpeed,           // percent not 3 digits in 001–100
  BadFlags,           // flags not 4 upper-case hex digits
  BadCode,            // error code not 8 upper-case hex digits
  BadPose,            // $C: position not ±dddd.ddd or angle not ±ddd.ddd within ±180.000°
};
[[nodiscard]] const char* to_string(ParseError e);

struct Frame {
  FrameType type = FrameType::Query;
  std::uint32_t seq = 0;
  JointsMilliDeg joints_mdeg{};  // $J, $S
  std::uint16_t flags = 0;       // $S
  std::uint32_t code = 0;        // $E
  int speed_percent = 0;         // $V
  std::array<std::int32_t, 3> position_um{};    // $C: flange x, y, z in micrometres (the wire's resolution)
  std::array<std::int32_t, 3> rotation_mdeg{};  // $C: RX, RY, RZ in millidegrees, R = Rz(RZ)·Ry(RY)·Rx(RX)
};

struct ParseResult {
  ParseError error = ParseError::Empty;
  Frame frame{};
  [[nodiscard]] bool ok() const { return error == ParseError::Ok; }
};

// Parses one complete line, '$' to CR inclusive.
[[nodiscard]] ParseResult parse_frame(std::span<const std::uint8_t> line);
[[nodiscard]] ParseResult parse_frame(std::string_view line);

// XOR of the bytes (the checksum rule: applied to the bytes between '$' and '*').
[[nodiscard]] std::uint8_t xor_checksum(std::span<const std::uint8_t> bytes);

// Formatting. Each returns the number of bytes written (the frame's fixed size) or 0 when the
// value cannot be sent (sequence > 99999, joint beyond ±360°, percent outside 1–100, buffer too small).
using FrameBuffer = std::array<std::uint8_t, kMaxFrameBytes>;
[[nodiscard]] std::size_t format_joint(std::span<std::uint8_t> out, std::uint32_t seq, const JointsMilliDeg& q);
[[nodiscard]] std::size_t format_query(std::span<std::uint8_t> out, std::uint32_t seq);
[[nodiscard]] std::size_t format_hold(std::span<std::uint8_t> out, std::uint32_t seq);
[[nodiscard]] std::size_t format_speed(std::span<std::uint8_t> out, std::uint32_t seq, int percent);
[[nodiscard]] std::size_t format_state(std::span<std::uint8_t> out, std::uint32_t seq, const JointsMilliDeg& q,
                                       std::uint16_t flags);
[[nodiscard]] std::size_t format_error(std::span<std::uint8_t> out, std::uint32_t seq, std::uint32_t code);
[[nodiscard]] std::size_t format_ack(std::span<std::uint8_t> out, std::uint32_t seq);
[[nodiscard]] std::size_t format_pose_request(std::span<std::uint8_t> out, std::uint32_t seq);
[[nodiscard]] std::size_t format_pose(std::span<std::uint8_t> out, std::uint32_t seq,
                                      const std::array<std::int32_t, 3>& position_um,
                                      const std::array<std::int32_t, 3>& rotation_mdeg);
// Any parsed frame back to bytes (used by the mock and by round-trip tests).
[[nodiscard]] std::size_t format_frame(std::span<std::uint8_t> out, const Frame& f);

// Degrees ↔ wire millidegrees (round half away from zero). Returns false for a non-finite value or
// one beyond the protocol range; `out` is then untouched.
[[nodiscard]] bool degrees_to_mdeg(double deg, std::int32_t& out);
[[nodiscard]] constexpr double mdeg_to_degrees(std::int32_t mdeg) { return static_cast<double>(mdeg) / 1000.0; }

// A pose ↔ its $C fields: position in metres ↔ micrometres, rotation matrix ↔ RX, RY, RZ (DENSO's
// fixed-axis X-Y-Z angles, R = Rz·Ry·Rx). False (outputs untouched) for a non-finite value or one the
// wire cannot carry. At RY = ±90° RX and RZ are not unique; the decomposition puts RX = 0 there.
[[nodiscard]] bool pose_to_wire(const Pose& pose, std::array<std::int32_t, 3>& position_um,
                                std::array<std::int32_t, 3>& rotation_mdeg);
[[nodiscard]] Pose wire_to_pose(const std::array<std::int32_t, 3>& position_um,
                                const std::array<std::int32_t, 3>& rotation_mdeg);

// Sequence arithmetic modulo 100000: the next number, and whether `a` is older than `b` (within half
// the range, so a wrap 99999 → 00000 is "newer").
[[nodiscard]] constexpr std::uint32_t next_seq(std::uint32_t s) { return s >= kMaxSequence ? 0 : s + 1; }
[[nodiscard]] constexpr bool seq_older(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t modulus = kMaxSequence + 1;
  const std::uint32_t diff = (b + modulus - a) % modulus;  // how far b is ahead of a
  return diff != 0 && diff < modulus / 2;
}

// Wire time of `bytes` at `baud` with 8N1 framing: 10 bit times per byte (start + 8 data + stop).
[[nodiscard]] constexpr Nanoseconds wire_time(std::size_t bytes, std::uint32_t baud) {
  if (baud == 0) return 0;
  const auto bits = static_cast<Nanoseconds>(bytes) * 10;
  return (bits * kNsPerSec + static_cast<Nanoseconds>(baud) - 1) / static_cast<Nanoseconds>(baud);  // ceil
}
// One closed-loop exchange (thesis §4.5.2, Fig. 4.20: t_cl − t_ct): $J and $Q out back to back, the
// controller's response time after the $Q has arrived, then $S back.
[[nodiscard]] constexpr Nanoseconds closed_loop_exchange_time(std::uint32_t baud, Nanoseconds response_time) {
  return wire_time(kJointFrameBytes + kQueryFrameBytes + kStateFrameBytes, baud) + response_time;
}
// One open-loop command (t_op − t_ct): $J on the wire, then the controller's response time.
[[nodiscard]] constexpr Nanoseconds open_loop_command_time(std::uint32_t baud, Nanoseconds response_time) {
  return wire_time(kJointFrameBytes, baud) + response_time;
}

// Splits an incoming byte stream into candidate lines. Bytes before a '$' are garbage (counted, not
// kept); a '$' inside a line restarts the line (a truncated frame followed by a good one loses only
// the truncated one); a line longer than kMaxLineBytes is dropped as garbage. Fixed storage.
class LineAssembler {
 public:
  // Feeds one byte. Returns true when `line()` holds a complete line ending in CR.
  bool push(std::uint8_t byte);
  [[nodiscard]] std::span<const std::uint8_t> line() const { return {buf_.data(), len_}; }
  void reset() { len_ = 0; in_line_ = false; complete_ = false; }
  [[nodiscard]] std::uint64_t garbage_bytes() const { return garbage_bytes_; }
  [[nodiscard]] std::uint64_t dropped_lines() const { return dropped_lines_; }  // overlong or restarted

 private:
  std::array<std::uint8_t, kMaxLineBytes> buf_{};
  std::size_t len_ = 0;
  bool in_line_ = false;
  bool complete_ = false;
  std::uint64_t garbage_bytes_ = 0;
  std::uint64_t dropped_lines_ = 0;
};

}  // namespace vf2::hal::line
