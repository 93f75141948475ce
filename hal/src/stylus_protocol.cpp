#include "vf2/hal/stylus_protocol.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::hal::stylus {

namespace {
void put_i32(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}
void put_i16(std::uint8_t* p, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  p[0] = static_cast<std::uint8_t>(u);
  p[1] = static_cast<std::uint8_t>(u >> 8);
}
std::int32_t get_i32(const std::uint8_t* p) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return static_cast<std::int32_t>(u);
}
std::int16_t get_i16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}
std::int32_t to_i32(double v) { return static_cast<std::int32_t>(std::lround(std::clamp(v, -2.0e9, 2.0e9))); }
std::int16_t to_i16(double v) { return static_cast<std::int16_t>(std::lround(std::clamp(v, -32767.0, 32767.0))); }
}  // namespace

std::uint8_t checksum(std::span<const std::uint8_t> bytes) {
  unsigned sum = 0;
  for (std::uint8_t b : bytes) sum += b;
  return static_cast<std::uint8_t>(0xFFu - (sum & 0xFFu));
}

std::array<std::uint8_t, kStateBytes> encode_state(const StylusState& s) {
  std::array<std::uint8_t, kStateBytes> f{};
  f[0] = kSync;
  f[1] = kStateType;
  f[2] = s.seq;
  f[3] = s.buttons;
  for (int a = 0; a < 3; ++a) put_i32(&f[4 + 4 * static_cast<std::size_t>(a)], to_i32(s.position_m[a] / kPositionLsbM));
  Eigen::Quaterniond q = s.orientation;
  if (q.norm() > 0.0) q.normalize();
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (std::size_t i = 0; i < 4; ++i) put_i16(&f[16 + 2 * i], to_i16(c[i] / kQuaternionLsb));
  f[24] = s.flags;
  f[25] = checksum(std::span<const std::uint8_t>(f.data(), kStateBytes - 1));
  return f;
}

std::optional<StylusState> decode_state(std::span<const std::uint8_t, kStateBytes> f) {
  if (f[0] != kSync || f[1] != kStateType || checksum(f.first(kStateBytes - 1)) != f[kStateBytes - 1]) return std::nullopt;
  StylusState s;
  s.seq = f[2];
  s.buttons = f[3];
  for (int a = 0; a < 3; ++a) s.position_m[a] = get_i32(&f[4 + 4 * static_cast<std::size_t>(a)]) * kPositionLsbM;
  double c[4];
  for (std::size_t i = 0; i < 4; ++i) c[i] = get_i16(&f[16 + 2 * i]) * kQuaternionLsb;
  Eigen::Quaterniond q(c[0], c[1], c[2], c[3]);
  // Q14 rounding leaves |q| within ~2e-4 of 1; anything further is a broken frame, not a pose.
  if (std::fabs(q.norm() - 1.0) > 0.01) return std::nullopt;
  s.orientation = q.normalized();
  s.flags = f[24];
  return s;
}

std::array<std::uint8_t, kForceBytes> encode_force(std::uint8_t seq, const Vec3& force_n) {
  std::array<std::uint8_t, kForceBytes> f{};
  f[0] = kSync;
  f[1] = kForceType;
  f[2] = seq;
  for (int a = 0; a < 3; ++a) {
    const double v = std::isfinite(force_n[a]) ? force_n[a] / kForceLsbN : 0.0;
    put_i16(&f[3 + 2 * static_cast<std::size_t>(a)], to_i16(v));
  }
  f[9] = checksum(std::span<const std::uint8_t>(f.data(), kForceBytes - 1));
  return f;
}

std::optional<Vec3> decode_force(std::span<const std::uint8_t, kForceBytes> f) {
  if (f[0] != kSync || f[1] != kForceType || checksum(f.first(kForceBytes - 1)) != f[kForceBytes - 1]) return std::nullopt;
  Vec3 v;
  for (int a = 0; a < 3; ++a) v[a] = get_i16(&f[3 + 2 * static_cast<std::size_t>(a)]) * kForceLsbN;
  return v;
}

}  // namespace vf2::hal::stylus
