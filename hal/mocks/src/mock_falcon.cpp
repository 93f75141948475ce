#include "vf2/mocks/mock_falcon.hpp"

#include <cmath>
#include <stdexcept>

#include "vf2/hal/falcon_kinematics.hpp"

namespace vf2::mocks {

namespace fk = vf2::hal::falcon;
using hal::FtdiWireUnit;
using hal::Nanoseconds;

namespace {
bool try_counts_at(const Vec3& p_device, std::array<std::int32_t, 3>& out) {
  Vec3 theta;
  if (fk::inverse_kinematics(fk::device_to_kinematic(p_device), theta) != fk::KinStatus::Ok) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    std::int16_t c = 0;
    if (fk::angle_to_encoder(theta[static_cast<Eigen::Index>(i)], c) != fk::KinStatus::Ok) return false;
    out[i] = c;
  }
  return true;
}
// For positions already known to be reachable (the current grip) and for configuration checks.
std::array<std::int32_t, 3> counts_at(const Vec3& p_device) {
  std::array<std::int32_t, 3> out{0, 0, 0};
  if (!try_counts_at(p_device, out))
    throw std::invalid_argument("MockFalcon: configured position outside the Falcon's reach");
  return out;
}
}  // namespace

MockFalcon::MockFalcon(hal::FtdiWire& wire, MockFalconConfig config)
    : wire_(wire), cfg_(std::move(config)), outbox_(kOutboxCapacity), rng_(cfg_.seed | 1U) {
  if (cfg_.firmware.empty()) throw std::invalid_argument("MockFalcon: config.firmware must hold the expected image");
  grip_ = cfg_.grip_position_m;
  last_counts_ = counts_at(grip_);
  index_counts_ = counts_at(cfg_.homing_index_m);
  if (cfg_.firmware_running) start_firmware();
}

bool MockFalcon::rate_matches(std::uint32_t actual, std::uint32_t expected) const {
  const double rel = std::abs(static_cast<double>(actual) - static_cast<double>(expected)) / static_cast<double>(expected);
  return rel <= cfg_.baud_tolerance;
}

bool MockFalcon::set_grip_position(const Vec3& p_device) {
  std::array<std::int32_t, 3> counts{};
  if (!p_device.allFinite() || !try_counts_at(p_device, counts)) return false;
  grip_ = p_device;
  update_homing();
  return true;
}

std::array<std::int32_t, 3> MockFalcon::true_counts() const { return counts_at(grip_); }

// Homing: while the host holds the homing bit, a motor becomes homed when its arm passes the
// index mark; from then on its counter is absolute.
void MockFalcon::update_homing() {
  const auto now_counts = true_counts();
  if (phase_ == Phase::Running && homing_) {
    for (std::size_t i = 0; i < 3; ++i) {
      const std::int32_t before = last_counts_[i] - index_counts_[i];
      const std::int32_t after = now_counts[i] - index_counts_[i];
      const bool crossed = after == 0 || (before < 0) != (after < 0);
      if (crossed && (homed_ & (1U << i)) == 0) {
        homed_ = static_cast<std::uint8_t>(homed_ | (1U << i));
        count_offset_[i] = 0;
      }
    }
  }
  last_counts_ = now_counts;
}

std::array<std::int16_t, 3> MockFalcon::reported_encoders() const {
  const auto c = true_counts();
  std::array<std::int16_t, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = static_cast<std::int16_t>(c[i] - count_offset_[i]);
  return out;
}

Vec3 MockFalcon::cartesian_force() const {
  if (phase_ != Phase::Running) return Vec3::Zero();
  Vec3 f = Vec3::Zero();
  if (fk::joint_torque_to_force(fk::device_to_kinematic(grip_), fk::motor_commands_to_torque(motor_), f) !=
      fk::KinStatus::Ok)
    return Vec3::Zero();
  return f;
}

void MockFalcon::start_firmware() {
  phase_ = Phase::Running;
  // The firmware's counters start at zero wherever the arms are; homing makes them absolute.
  count_offset_ = true_counts();
  homed_ = 0;
  homing_ = false;
  leds_ = 0;
  motor_ = {0, 0, 0};
  framer_.reset();
}

void MockFalcon::reset_to_bootloader() {
  phase_ = Phase::Bootloader;
  handshake_window_ = {0, 0, 0};
  image_index_ = 0;
  homed_ = 0;
  homing_ = false;
  leds_ = 0;
  motor_ = {0, 0, 0};
}

void MockFalcon::step(Nanoseconds now) {
  if (script_ && phase_ != Phase::Unplugged) (void)set_grip_position(script_(now));
  FtdiWireUnit u;
  while (wire_.device_read(u)) on_unit(u, now);
  release(now);
}

void MockFalcon::on_unit(const FtdiWireUnit& u, Nanoseconds now) {
  if (phase_ == Phase::Unplugged) return;
  if (u.kind == FtdiWireUnit::Kind::DtrRise) {  // the reset pulse: back to the bootloader
    reset_to_bootloader();
    return;
  }
  if (u.kind == FtdiWireUnit::Kind::DtrFall) return;
  const std::uint8_t b = u.value;
  switch (phase_) {
    case Phase::Bootloader: {
      if (!rate_matches(u.baud, fk::boot::kHandshakeBaud)) { ++garbled_bytes_; return; }
      handshake_window_ = {handshake_window_[1], handshake_window_[2], b};
      if (handshake_window_ == fk::boot::kHandshakeRequest) {
        handshake_window_ = {0, 0, 0};
        if (faults_.ignore_next_handshakes > 0) { --faults_.ignore_next_handshakes; return; }
        ++handshakes_answered_;
        emit(fk::boot::kHandshakeReply, now);
        phase_ = Phase::Handshaken;
      }
      return;
    }
    case Phase::Handshaken: {
      if (!rate_matches(u.baud, hal::ftdi_baud_from_divisor(fk::boot::kLoadBaudDivisor))) { ++garbled_bytes_; return; }
      if (b != fk::boot::kSyncByte) { ++garbled_bytes_; return; }
      const std::uint8_t echo = b;
      emit(std::span<const std::uint8_t>(&echo, 1), now);
      phase_ = Phase::Loading;
      image_index_ = 0;
      image_matches_ = true;
      corrupt_this_upload_ = faults_.echo_mismatch_loads > 0;
      if (corrupt_this_upload_) --faults_.echo_mismatch_loads;
      return;
    }
    case Phase::Loading: {
      if (!rate_matches(u.baud, hal::ftdi_baud_from_divisor(fk::boot::kLoadBaudDivisor))) { ++garbled_bytes_; return; }
      std::uint8_t echo = b;
      if (corrupt_this_upload_ && static_cast<std::int64_t>(image_index_) == faults_.echo_mismatch_at_byte)
        echo = static_cast<std::uint8_t>(echo ^ 0xFFU);
      if (b != cfg_.firmware[image_index_]) image_matches_ = false;
      emit(std::span<const std::uint8_t>(&echo, 1), now);
      ++image_index_;
      if (image_index_ == cfg_.firmware.size()) {
        ++uploads_completed_;
        if (image_matches_) start_firmware();
        else phase_ = Phase::Crashed;
      }
      return;
    }
    case Phase::Running: {
      if (!rate_matches(u.baud, fk::boot::kRuntimeBaud)) { ++garbled_bytes_; return; }
      on_runtime_byte(b, now);
      return;
    }
    case Phase::Crashed:
    case Phase::Unplugged: return;
  }
}

void MockFalcon::on_runtime_byte(std::uint8_t b, Nanoseconds now) {
  if (!framer_.push(b)) return;
  fk::HostPacket cmd;
  if (fk::decode(framer_.frame(), cmd) != fk::PacketError::Ok) {
    ++bad_host_packets_;
    return;
  }
  ++host_packets_;
  motor_ = cmd.motor;
  rx_force_.observe(cmd.motor[0] != 0 || cmd.motor[1] != 0 || cmd.motor[2] != 0, now);
  leds_ = cmd.leds;
  homing_ = cmd.homing;
  update_homing();
  if (faults_.skip_next_replies > 0) { --faults_.skip_next_replies; return; }
  fk::DevicePacket reply;
  reply.encoder = reported_encoders();
  reply.buttons = buttons_;
  reply.homed = homed_;
  const fk::PacketBytes bytes = fk::encode(reply);
  std::size_t n = bytes.size();
  if (faults_.truncate_next_replies > 0) {
    --faults_.truncate_next_replies;
    n = std::min<std::size_t>(n, faults_.truncate_keep_bytes);
  }
  emit(std::span<const std::uint8_t>(bytes.data(), n), now);
  if (n == bytes.size()) tx_button1_.observe((buttons_ & 0x1) != 0, now);
}

bool MockFalcon::chance(double p) {
  if (p <= 0.0) return false;
  // xorshift64*: deterministic for a given seed.
  rng_ ^= rng_ >> 12U;
  rng_ ^= rng_ << 25U;
  rng_ ^= rng_ >> 27U;
  const std::uint64_t r = rng_ * 2685821657736338717ULL;
  return static_cast<double>(r >> 11U) * (1.0 / 9007199254740992.0) < p;
}

void MockFalcon::emit(std::span<const std::uint8_t> bytes, Nanoseconds now) {
  for (std::uint8_t b : bytes) {
    if (faults_.drop_next_bytes > 0) { --faults_.drop_next_bytes; continue; }
    if (chance(faults_.drop_probability)) continue;
    if (faults_.corrupt_next_bytes > 0) {
      --faults_.corrupt_next_bytes;
      b = static_cast<std::uint8_t>(b ^ 0x20U);
    } else if (chance(faults_.corrupt_probability)) {
      b = static_cast<std::uint8_t>(b ^ (1U << (rng_ % 8U)));  // any one bit: may still look valid
    }
    outbox_push(now + faults_.reply_delay_ns, b);
  }
  release(now);
}

void MockFalcon::outbox_push(Nanoseconds due, std::uint8_t b) {
  if (outbox_size_ == outbox_.size()) {
    ++outbox_overflows_;
    return;
  }
  outbox_[(outbox_head_ + outbox_size_) % outbox_.size()] = OutByte{due, b};
  ++outbox_size_;
}

void MockFalcon::release(Nanoseconds now) {
  while (outbox_size_ > 0 && outbox_[outbox_head_].due <= now) {
    const std::uint8_t b = outbox_[outbox_head_].byte;
    if (wire_.device_write(std::span<const std::uint8_t>(&b, 1)) == 0) break;  // wire full or unplugged
    outbox_head_ = (outbox_head_ + 1) % outbox_.size();
    --outbox_size_;
  }
}

void MockFalcon::inject_bytes(std::span<const std::uint8_t> raw, Nanoseconds now) {
  for (const std::uint8_t b : raw) outbox_push(now, b);
  release(now);
}

void MockFalcon::unplug() {
  wire_.unplug();
  outbox_head_ = outbox_size_ = 0;
  phase_ = Phase::Unplugged;
}

void MockFalcon::replug(Nanoseconds /*now*/) {
  wire_.replug();
  framer_.reset();
  reset_to_bootloader();  // power cycle: the firmware lives in RAM
  last_counts_ = true_counts();
}

}  // namespace vf2::mocks
