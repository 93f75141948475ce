#include "vf2/hal/falcon_protocol.hpp"

namespace vf2::hal::falcon {

const char* to_string(PacketError e) {
  switch (e) {
    case PacketError::Ok: return "ok";
    case PacketError::BadStart: return "byte 0 is not '<'";
    case PacketError::BadEnd: return "byte 15 is not '>'";
    case PacketError::BadNibble: return "a data byte is outside 0x41..0x50";
    case PacketError::BadStatus: return "status byte 13 out of range";
    case PacketError::BadPadding: return "byte 14 is not 0x41";
    case PacketError::BadValue: return "field out of range";
  }
  return "unknown";
}

namespace {

constexpr std::uint8_t kNibbleMax = kByteOffset + 0x0F;

void put_int16(PacketBytes& b, std::size_t first, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);  // two's complement bits, as on the wire
  for (std::size_t k = 0; k < 4; ++k)
    b[first + k] = static_cast<std::uint8_t>(kByteOffset + ((u >> (4U * k)) & 0x0FU));
}

bool get_int16(const PacketBytes& b, std::size_t first, std::int16_t& v) {
  std::uint16_t u = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::uint8_t c = b[first + k];
    if (c < kByteOffset || c > kNibbleMax) return false;
    u = static_cast<std::uint16_t>(u | (static_cast<std::uint16_t>(c - kByteOffset) << (4U * k)));
  }
  v = static_cast<std::int16_t>(u);
  return true;
}

PacketError check_frame(const PacketBytes& b) {
  if (b[0] != kPacketStart) return PacketError::BadStart;
  if (b[15] != kPacketEnd) return PacketError::BadEnd;
  return PacketError::Ok;
}

}  // namespace

PacketBytes encode(const HostPacket& p) {
  PacketBytes b{};
  b[0] = kPacketStart;
  for (std::size_t m = 0; m < 3; ++m) put_int16(b, 1 + 4 * m, p.motor[m]);
  const auto status = static_cast<std::uint8_t>((p.leds & kLedMask) | (p.homing ? kHomingBit : 0U));
  b[13] = static_cast<std::uint8_t>(kByteOffset + status);
  b[14] = kByteOffset;
  b[15] = kPacketEnd;
  return b;
}

PacketBytes encode(const DevicePacket& p) {
  PacketBytes b{};
  b[0] = kPacketStart;
  for (std::size_t m = 0; m < 3; ++m) put_int16(b, 1 + 4 * m, p.encoder[m]);
  const auto status = static_cast<std::uint8_t>((p.buttons & kButtonMask) | ((p.homed & kAllMotorsHomed) << 4U));
  b[13] = static_cast<std::uint8_t>(kByteOffset + status);
  b[14] = kByteOffset;
  b[15] = kPacketEnd;
  return b;
}

PacketError decode(const PacketBytes& b, HostPacket& out) {
  if (const PacketError e = check_frame(b); e != PacketError::Ok) return e;
  HostPacket p;
  for (std::size_t m = 0; m < 3; ++m)
    if (!get_int16(b, 1 + 4 * m, p.motor[m])) return PacketError::BadNibble;
  if (b[13] < kByteOffset || b[13] > kNibbleMax) return PacketError::BadStatus;
  const auto status = static_cast<std::uint8_t>(b[13] - kByteOffset);
  if (b[14] != kByteOffset) return PacketError::BadPadding;
  p.homing = (status & kHomingBit) != 0;
  p.leds = static_cast<std::uint8_t>(status & kLedMask);
  out = p;
  return PacketError::Ok;
}

PacketError decode(const PacketBytes& b, DevicePacket& out) {
  if (const PacketError e = check_frame(b); e != PacketError::Ok) return e;
  DevicePacket p;
  for (std::size_t m = 0; m < 3; ++m)
    if (!get_int16(b, 1 + 4 * m, p.encoder[m])) return PacketError::BadNibble;
  // Status carries 7 bits (buttons + homed flags): 0x41..0xC0.
  if (b[13] < kByteOffset || b[13] > kByteOffset + 0x7F) return PacketError::BadStatus;
  if (b[14] < kByteOffset || b[14] > kNibbleMax) return PacketError::BadNibble;
  const auto status = static_cast<std::uint8_t>(b[13] - kByteOffset);
  p.buttons = static_cast<std::uint8_t>(status & kButtonMask);
  p.homed = static_cast<std::uint8_t>((status >> 4U) & kAllMotorsHomed);
  out = p;
  return PacketError::Ok;
}

bool PacketFramer::push(std::uint8_t byte) {
  if (byte == kPacketStart) {
    if (fill_ != 0) ++broken_frames_;  // a new start inside a frame: the partial one was truncated
    frame_[0] = byte;
    fill_ = 1;
    return false;
  }
  if (fill_ == 0) {
    ++discarded_bytes_;
    return false;
  }
  frame_[fill_++] = byte;
  if (fill_ == kPacketBytes) {
    fill_ = 0;
    if (byte == kPacketEnd) return true;
    ++broken_frames_;  // 16 bytes without the closing '>'
    return false;
  }
  if (byte == kPacketEnd) {  // closed too early
    ++broken_frames_;
    fill_ = 0;
  }
  return false;
}

}  // namespace vf2::hal::falcon
