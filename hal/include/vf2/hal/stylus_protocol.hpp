#pragma once
// The 6-DOF stylus wire protocol (position + orientation in, 3-DOF force out; a Phantom-Omni-class
// device behind a serial bridge): the pure codec shared by the driver (drivers/stylus) and the mock
// (hal/mocks/mock_stylus.hpp). Byte layout and timing: hal/mocks/STYLUS_PROTOCOL.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "vf2/core/types.hpp"

namespace vf2::hal::stylus {

inline constexpr std::uint8_t kSync = 0xA5;
inline constexpr std::uint8_t kStateType = 0x36;  // '6': device → host, the stylus state
inline constexpr std::uint8_t kForceType = 0x46;  // 'F': host → device, the force command
inline constexpr std::size_t kStateBytes = 26;
inline constexpr std::size_t kForceBytes = 10;
inline constexpr double kPositionLsbM = 1e-6;       // int32 µm
inline constexpr double kQuaternionLsb = 1.0 / 16384.0;  // int16 Q14
inline constexpr double kForceLsbN = 1e-3;          // int16 mN
inline constexpr std::uint8_t kFlagHomed = 0x01;

struct StylusState {
  std::uint8_t seq = 0;
  std::uint8_t buttons = 0;
  std::uint8_t flags = kFlagHomed;
  Vec3 position_m = Vec3::Zero();                                   // device frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // device frame, unit
};

// The checksum of both frames: 0xFF − (sum of the bytes before it mod 256).
[[nodiscard]] std::uint8_t checksum(std::span<const std::uint8_t> bytes);

// Encodes the state (position clamped to ±2 km of int32 µm, the quaternion normalised first).
[[nodiscard]] std::array<std::uint8_t, kStateBytes> encode_state(const StylusState& s);
// Decodes one state frame; nullopt on a wrong sync/type/checksum or a quaternion far from unit.
[[nodiscard]] std::optional<StylusState> decode_state(std::span<const std::uint8_t, kStateBytes> frame);

// Encodes a force command (N, device frame; each axis saturated to ±32.767 N).
[[nodiscard]] std::array<std::uint8_t, kForceBytes> encode_force(std::uint8_t seq, const Vec3& force_n);
// Decodes one force frame: the force in N, nullopt on a wrong sync/type/checksum.
[[nodiscard]] std::optional<Vec3> decode_force(std::span<const std::uint8_t, kForceBytes> frame);

// Finds frames of `Bytes` bytes starting with kSync, `type` in a byte stream (garbage skipped, counted).
template <std::size_t Bytes>
class Framer {
 public:
  explicit Framer(std::uint8_t type) : type_(type) {}
  // Feeds one byte; true when buf() holds a complete candidate frame (checksum not yet checked).
  bool push(std::uint8_t b) {
    if (n_ == 0 && b != kSync) {
      ++discarded_;
      return false;
    }
    if (n_ == 1 && b != type_) {
      discarded_ += 1;
      n_ = b == kSync ? 1 : 0;
      return false;
    }
    buf_[n_++] = b;
    if (n_ < Bytes) return false;
    n_ = 0;
    return true;
  }
  [[nodiscard]] std::span<const std::uint8_t, Bytes> frame() const { return std::span<const std::uint8_t, Bytes>(buf_); }
  [[nodiscard]] std::uint64_t discarded() const { return discarded_; }
  void reset() { n_ = 0; }

 private:
  std::uint8_t type_;
  std::array<std::uint8_t, Bytes> buf_{};
  std::size_t n_ = 0;
  std::uint64_t discarded_ = 0;
};

}  // namespace vf2::hal::stylus
