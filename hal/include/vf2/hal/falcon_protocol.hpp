#pragma once
// The Novint Falcon firmware's runtime packets (16 bytes each way, host-driven at 1 kHz) and the
// bootloader's byte constants. Pure codecs shared by drivers/falcon and hal/mocks' MockFalcon.
//
//  byte 0 '<', byte 15 '>'; bytes 1–14 are offset by 0x41.
//  host → device: bytes 1–12 three int16 motor commands, 4 nibbles each, least significant first;
//                 byte 13 = 0x41 + (homing 0x01 | green 0x02 | blue 0x04 | red 0x08); byte 14 = 0x41.
//  device → host: bytes 1–12 three int16 encoder counts (same nibble layout);
//                 byte 13 − 0x41: bits 0–3 grip buttons, bits 4–6 homed flags of motors 1–3;
//                 byte 14 is a nibble we do not interpret.
// '<' (0x3C) and '>' (0x3E) are below 0x41, so they can never occur inside a valid packet: a '<'
// always starts a packet, which is what makes resynchronisation after garbage exact.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace vf2::hal::falcon {

inline constexpr std::size_t kPacketBytes = 16;
inline constexpr std::uint8_t kPacketStart = '<';
inline constexpr std::uint8_t kPacketEnd = '>';
inline constexpr std::uint8_t kByteOffset = 0x41;
using PacketBytes = std::array<std::uint8_t, kPacketBytes>;

inline constexpr std::uint8_t kHomingBit = 0x01;
inline constexpr std::uint8_t kLedGreen = 0x02;
inline constexpr std::uint8_t kLedBlue = 0x04;
inline constexpr std::uint8_t kLedRed = 0x08;
inline constexpr std::uint8_t kLedMask = kLedGreen | kLedBlue | kLedRed;
inline constexpr std::uint8_t kButtonMask = 0x0F;     // 4-button grip: 0x1, 0x2, 0x4, 0x8
inline constexpr std::uint8_t kAllMotorsHomed = 0x07; // homed flags, bit i = motor i

struct HostPacket {
  std::array<std::int16_t, 3> motor{0, 0, 0};  // firmware units (torque·10000, see falcon_kinematics)
  bool homing = false;
  std::uint8_t leds = 0;  // kLedGreen | kLedBlue | kLedRed
  friend bool operator==(const HostPacket&, const HostPacket&) = default;
};

struct DevicePacket {
  std::array<std::int16_t, 3> encoder{0, 0, 0};
  std::uint8_t buttons = 0;  // bits 0–3
  std::uint8_t homed = 0;    // bits 0–2, motor i homed
  friend bool operator==(const DevicePacket&, const DevicePacket&) = default;
};

enum class PacketError : std::uint8_t {
  Ok = 0,
  BadStart,    // byte 0 is not '<'
  BadEnd,      // byte 15 is not '>'
  BadNibble,   // a byte of 1–12 (or 14) is not 0x41..0x50
  BadStatus,   // byte 13 out of range (host: 0x41..0x50; device: 0x41..0xC0)
  BadPadding,  // host packet byte 14 is not 0x41
  BadValue,    // a field to encode is out of range (LED/button bits)
};
[[nodiscard]] const char* to_string(PacketError e);

[[nodiscard]] PacketBytes encode(const HostPacket& p);
[[nodiscard]] PacketBytes encode(const DevicePacket& p);
[[nodiscard]] PacketError decode(const PacketBytes& bytes, HostPacket& out);
[[nodiscard]] PacketError decode(const PacketBytes& bytes, DevicePacket& out);

// Reassembles 16-byte '<'…'>' frames from a byte stream that may split, drop or corrupt bytes.
// Rules: bytes outside a frame that are not '<' are discarded; a '<' inside a frame restarts the
// frame there (the partial one counts as broken); a '>' before byte 15, or byte 15 not being '>',
// breaks the frame. The frame's content is validated by decode() — the caller counts those.
class PacketFramer {
 public:
  // Feeds one byte; true when frame() holds a complete '<'…'>' frame of 16 bytes.
  bool push(std::uint8_t byte);
  [[nodiscard]] const PacketBytes& frame() const { return frame_; }
  void reset() { fill_ = 0; }
  [[nodiscard]] std::size_t pending() const { return fill_; }
  [[nodiscard]] std::uint64_t discarded_bytes() const { return discarded_bytes_; }
  [[nodiscard]] std::uint64_t broken_frames() const { return broken_frames_; }

 private:
  PacketBytes frame_{};
  std::size_t fill_ = 0;
  std::uint64_t discarded_bytes_ = 0;
  std::uint64_t broken_frames_ = 0;
};

// Bootloader (firmware loader) constants.
namespace boot {
inline constexpr std::array<std::uint8_t, 3> kHandshakeRequest{0x0A, 0x43, 0x0D};
inline constexpr std::array<std::uint8_t, 4> kHandshakeReply{0x0A, 0x44, 0x2C, 0x0D};
inline constexpr std::uint8_t kSyncByte = 0x41;
inline constexpr std::uint32_t kHandshakeBaud = 9600;
inline constexpr std::uint16_t kLoadBaudDivisor = 0x15;  // FTDI divisor: 3 MHz / 21 ≈ 142,857 baud
inline constexpr std::uint32_t kRuntimeBaud = 1456312;   // ≈ 1.456 Mbaud
inline constexpr std::uint8_t kBootLatencyMs = 16;
inline constexpr std::uint8_t kRuntimeLatencyMs = 1;
}  // namespace boot

}  // namespace vf2::hal::falcon
