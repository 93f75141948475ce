#include "vf2/drivers/stylus/stylus_device.hpp"

#include <array>
#include <cmath>

namespace vf2::drivers::stylus {

using hal::HapticResult;
using hal::HapticState;

StylusDevice::StylusDevice(hal::ByteStream& stream, const StylusConfig& config) : stream_(stream), cfg_(config) {}

hal::HapticCapabilities StylusDevice::capabilities() const {
  hal::HapticCapabilities c;
  c.has_orientation = true;
  c.has_torque = false;  // 3-DOF force: moments are reported by the haptic loop, not rendered
  c.button_count = 8;
  c.needs_homing = false;
  c.max_force_n = cfg_.max_force_n;
  c.workspace_min_m = cfg_.workspace_min_m;
  c.workspace_max_m = cfg_.workspace_max_m;
  c.nominal_rate_hz = 1000.0;
  return c;
}

HapticResult StylusDevice::fail(HapticResult r, const char* why) {
  error_ = why;
  state_ = HapticState::Fault;
  health_.connected = false;
  return r;
}

HapticResult StylusDevice::configure(hal::Nanoseconds now) {
  if (state_ != HapticState::Unconfigured && state_ != HapticState::Configuring) return HapticResult::WrongState;
  if (!stream_.is_open() && stream_.open() != hal::StreamError::Ok) {
    error_ = "stylus: the byte stream could not be opened";
    return HapticResult::DeviceNotFound;
  }
  stream_.discard_input();
  framer_.reset();
  have_state_ = false;
  watch_since_ = now;
  health_ = hal::HapticHealth{};
  health_.connected = true;
  state_ = HapticState::Inactive;
  error_ = "";
  return HapticResult::Ok;
}

HapticResult StylusDevice::activate(hal::Nanoseconds now) {
  if (state_ != HapticState::Inactive) return HapticResult::WrongState;
  watch_since_ = have_state_ ? health_.last_valid_ns : now;
  state_ = HapticState::Active;
  return HapticResult::Ok;
}

void StylusDevice::drain(hal::Nanoseconds now) {
  std::array<std::uint8_t, 256> buf{};
  for (int k = 0; k < 16; ++k) {  // bounded: 4 KiB per read, ~150 frames
    const hal::IoResult r = stream_.read(buf, 0);
    if (!r.ok() || r.bytes == 0) break;
    for (std::size_t i = 0; i < r.bytes; ++i) {
      if (!framer_.push(buf[i])) continue;
      if (const auto s = hal::stylus::decode_state(framer_.frame())) {
        last_ = *s;
        have_state_ = true;
        fresh_ = true;
        ++health_.packets_received;
        health_.last_valid_ns = now;
        watch_since_ = now;
      } else {
        ++health_.bad_packets;
      }
    }
  }
  health_.discarded_bytes = framer_.discarded();
}

HapticResult StylusDevice::read(hal::Nanoseconds now, hal::HapticSample& out) {
  if (state_ != HapticState::Active && state_ != HapticState::Inactive) return HapticResult::WrongState;
  fresh_ = false;
  drain(now);
  if (now - watch_since_ > cfg_.lost_timeout) return fail(HapticResult::DeviceLost, "stylus: no valid state frame within the lost timeout");
  if (!fresh_) ++health_.late_reads;
  out.stamp_ns = now;
  out.fresh = fresh_;
  out.position_m = last_.position_m;
  out.orientation = last_.orientation;
  out.buttons = last_.buttons;
  out.homed = have_state_ && (last_.flags & hal::stylus::kFlagHomed) != 0;
  out.health = health_;
  return HapticResult::Ok;
}

HapticResult StylusDevice::write(hal::Nanoseconds, const hal::HapticCommand& command) {
  if (state_ != HapticState::Active && state_ != HapticState::Inactive) return HapticResult::WrongState;
  Vec3 f = Vec3::Zero();
  HapticResult result = HapticResult::Ok;
  if (!command.force_n.allFinite()) {
    result = HapticResult::InvalidCommand;  // zero force sent
    error_ = "stylus: non-finite force command refused";
  } else if (state_ == HapticState::Active) {
    for (int a = 0; a < 3; ++a) f[a] = std::fmax(-cfg_.max_force_n[a], std::fmin(cfg_.max_force_n[a], command.force_n[a]));
    if (f != command.force_n) ++health_.saturated_writes;
  }
  const auto frame = hal::stylus::encode_force(seq_++, f);
  const hal::IoResult w = stream_.write(frame, 0);
  if (!w.ok()) return fail(HapticResult::IoError, "stylus: the force frame could not be written");
  return result;
}

HapticResult StylusDevice::deactivate(hal::Nanoseconds now) {
  if (state_ == HapticState::Active) {
    state_ = HapticState::Inactive;
    (void)write(now, hal::HapticCommand{});
    return HapticResult::Ok;
  }
  if (state_ == HapticState::Inactive && stream_.is_open()) (void)write(now, hal::HapticCommand{});
  stream_.close();
  state_ = HapticState::Unconfigured;
  health_.connected = false;
  return HapticResult::Ok;
}

}  // namespace vf2::drivers::stylus
