#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/core/mutation.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "vf2/hal/falcon_kinematics.hpp"

namespace vf2::drivers::falcon {

namespace fp = vf2::hal::falcon;
using hal::HapticResult;
using hal::HapticState;
using hal::LinkStatus;
using hal::Nanoseconds;

namespace {
Nanoseconds seconds_to_ns(double s) { return static_cast<Nanoseconds>(std::llround(s * 1e9)); }
}  // namespace

FalconDevice::FalconDevice(hal::FtdiLink& link, config::FalconConfig config)
    : link_(link), cfg_(std::move(config)), loader_(link_, cfg_.io), position_kin_(fp::kDeviceOriginInKinematic) {}

hal::HapticCapabilities FalconDevice::capabilities() const {
  hal::HapticCapabilities c;
  c.has_velocity = true;
  c.has_orientation = false;
  c.has_torque = false;
  c.button_count = 4;
  c.needs_homing = cfg_.homing.required;
  c.max_force_n = Vec3(cfg_.max_force_xy_n, cfg_.max_force_xy_n, cfg_.max_force_z_n);
  c.workspace_min_m = Vec3::Constant(-fp::kWorkspaceHalfSide);
  c.workspace_max_m = Vec3::Constant(fp::kWorkspaceHalfSide);
  c.nominal_rate_hz = 1000.0;
  return c;
}

HapticResult FalconDevice::enter_fault(HapticResult why, std::string message, Nanoseconds now) {
  state_ = HapticState::Fault;
  error_ = std::move(message);
  health_.connected = false;
  if (why == HapticResult::DeviceLost && lost_at_ < 0) lost_at_ = now;
  return why;
}

HapticResult FalconDevice::configure(Nanoseconds now) {
  if (state_ == HapticState::Active || state_ == HapticState::Inactive) return HapticResult::WrongState;
  if (state_ == HapticState::Unconfigured || state_ == HapticState::Fault) {
    link_.close();
    const LinkStatus s = link_.open();
    if (s != LinkStatus::Ok) {
      state_ = HapticState::Fault;
      error_ = std::string("Falcon: ") + link_.last_error();
      return s == LinkStatus::NotFound ? HapticResult::DeviceNotFound : HapticResult::IoError;
    }
    firmware_.clear();
    if (!cfg_.firmware_path.empty()) {
      // Init time: file I/O is allowed here, never in read()/write().
      std::ifstream in(cfg_.firmware_path, std::ios::binary);
      if (!in) {
        state_ = HapticState::Fault;
        error_ = "Falcon: [falcon] firmware_path '" + cfg_.firmware_path + "' cannot be opened (" +
                 std::strerror(errno) + "): put the Falcon firmware image from Novint's driver/SDK there, "
                 "readable by the controller's user, or correct the path";
        return HapticResult::FirmwareMissing;
      }
      // The Falcon's RAM is far smaller than this: a larger file is not its firmware.
      constexpr std::streamoff kMaxImageBytes = 1 << 20;
      in.seekg(0, std::ios::end);
      const std::streamoff size = in.tellg();
      in.seekg(0, std::ios::beg);
      if (size > kMaxImageBytes) {
        state_ = HapticState::Fault;
        error_ = "Falcon: firmware image '" + cfg_.firmware_path + "' is " + std::to_string(size) +
                 " bytes, more than 1 MiB: not a Falcon firmware image (check [falcon] firmware_path)";
        return HapticResult::FirmwareMissing;
      }
      firmware_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      if (firmware_.empty()) {
        state_ = HapticState::Fault;
        error_ = "Falcon: firmware image '" + cfg_.firmware_path + "' is empty";
        return HapticResult::FirmwareMissing;
      }
    }
    loader_.start(firmware_, cfg_.firmware_path.empty() ? "(none)" : "'" + cfg_.firmware_path + "'", now);
    lost_at_ = -1;
    state_ = HapticState::Configuring;
  }
  const LoaderOutcome o = loader_.step(now);
  switch (o) {
    case LoaderOutcome::Pending: return HapticResult::Pending;
    case LoaderOutcome::Failed:
      state_ = HapticState::Fault;
      error_ = loader_.error();
      return loader_.failure();
    case LoaderOutcome::AlreadyRunning:
    case LoaderOutcome::Loaded: break;
  }
  firmware_uploaded_ = o == LoaderOutcome::Loaded;
  framer_ = fp::PacketFramer{};
  decode_failures_ = 0;
  implausible_packets_ = 0;
  have_rejected_ = false;
  health_ = hal::HapticHealth{};
  health_.connected = true;
  health_.last_valid_ns = now;
  have_position_ = false;
  velocity_.setZero();
  position_kin_ = fp::kDeviceOriginInKinematic;
  on_packet(loader_.probe_packet(), now);
  state_ = HapticState::Inactive;
  error_.clear();
  return HapticResult::Ok;
}

HapticResult FalconDevice::activate(Nanoseconds /*now*/) {
  if (state_ == HapticState::Active) return HapticResult::Ok;
  if (state_ != HapticState::Inactive) return HapticResult::WrongState;
  state_ = HapticState::Active;
  return HapticResult::Ok;
}

HapticResult FalconDevice::deactivate(Nanoseconds /*now*/) {
  if (state_ == HapticState::Active) {
    state_ = HapticState::Inactive;
    return send(idle_packet());
  }
  if (state_ == HapticState::Inactive) (void)send(idle_packet());
  link_.close();
  state_ = HapticState::Unconfigured;
  return HapticResult::Ok;
}

// The wire has no checksum: a flipped bit in a high nibble would teleport the grip. Reject an
// encoder step larger than max_counts_per_ms × elapsed ms from the last accepted packet, unless
// the previous packet (also rejected) agrees with this one — a real fast motion re-anchors after
// one packet. Homing makes the counters absolute (a legitimate jump), so a change of the homed
// flags is always accepted.
bool FalconDevice::plausible(const fp::DevicePacket& p, Nanoseconds now) {
  const std::int64_t per_ms = cfg_.io.max_counts_per_ms;
  if (per_ms <= 0 || p.homed != homed_) return true;
  const double elapsed_ms = std::max(1.0, static_cast<double>(now - last_packet_ns_) * 1e-6);
  const auto limit = static_cast<double>(per_ms) * elapsed_ms;
  auto close = [limit](const std::array<std::int16_t, 3>& a, const std::array<std::int16_t, 3>& b) {
    for (std::size_t i = 0; i < 3; ++i)
      if (std::abs(static_cast<double>(a[i]) - static_cast<double>(b[i])) > limit) return false;
    return true;
  };
  if (close(p.encoder, encoders_)) {
    have_rejected_ = false;
    return true;
  }
  if (have_rejected_ && close(p.encoder, rejected_.encoder)) {
    have_rejected_ = false;
    return true;
  }
  rejected_ = p;
  have_rejected_ = true;
  return false;
}

void FalconDevice::on_packet(const fp::DevicePacket& p, Nanoseconds now) {
  ++health_.packets_received;
  packets_sent_since_valid_ = 0;
  encoders_ = p.encoder;
  buttons_ = p.buttons;
  homed_ = p.homed;
  Vec3 theta;
  for (std::size_t i = 0; i < 3; ++i) theta[static_cast<Eigen::Index>(i)] = fp::encoder_to_angle(p.encoder[i]);
  Vec3 solved = position_kin_;
  const fp::FkResult fk = fp::forward_kinematics(theta, position_kin_, solved);
  if (fk.status != fp::KinStatus::Ok) {
    ++health_.kinematics_failures;  // keep the last position; e.g. unhomed counts far off
  } else {
    if (have_position_) {
      const double dt = static_cast<double>(now - last_packet_ns_) * 1e-9;
      if (dt > 0.0) {
        // First-order low-pass of the backward difference.
        const double alpha = 1.0 - std::exp(-2.0 * kPi * cfg_.velocity_cutoff_hz * dt);
        velocity_ += alpha * ((solved - position_kin_) / dt - velocity_);
      }
    }
    position_kin_ = solved;
    have_position_ = true;
  }
  last_packet_ns_ = now;
  health_.last_valid_ns = now;
}

HapticResult FalconDevice::drain(Nanoseconds now, bool& fresh) {
  std::array<std::uint8_t, 256> buf{};
  for (int guard = 0; guard < 16; ++guard) {  // at most 4 KiB per tick: bounded
    const hal::FtdiIoResult r = link_.read(buf);
    if (r.status != LinkStatus::Ok) {
      return enter_fault(r.status == LinkStatus::Disconnected ? HapticResult::DeviceLost : HapticResult::IoError,
                         std::string("Falcon: USB read failed: ") + link_.last_error(), now);
    }
    if (r.bytes == 0) break;
    for (std::size_t i = 0; i < r.bytes; ++i) {
      if (!framer_.push(buf[i])) continue;
      fp::DevicePacket p;
      if (fp::decode(framer_.frame(), p) != fp::PacketError::Ok) {
        ++decode_failures_;
        continue;
      }
      if (!plausible(p, now)) {
        ++implausible_packets_;
        continue;
      }
      on_packet(p, now);
      fresh = true;
    }
  }
  health_.bad_packets = decode_failures_ + implausible_packets_ + framer_.broken_frames();
  return HapticResult::Ok;
}

HapticResult FalconDevice::read(Nanoseconds now, hal::HapticSample& out) {
  if (state_ == HapticState::Fault) return HapticResult::DeviceLost;
  if (state_ != HapticState::Inactive && state_ != HapticState::Active) return HapticResult::WrongState;
  bool fresh = false;
  if (const HapticResult r = drain(now, fresh); r != HapticResult::Ok) return r;
  health_.discarded_bytes = framer_.discarded_bytes();
  if (!fresh) {
    ++health_.late_reads;
    if (now - health_.last_valid_ns >= seconds_to_ns(cfg_.io.lost_timeout_s) * (VF2_MUTANT(26) ? 50 : 1)) {
      char msg[512];
      if (packets_sent_since_valid_ == 0) {
        // Not the device's fault: it answers only the packets it receives, and none was sent. Still a
        // lost device for the runtime (no fresh position), but the message names the real cause.
        std::snprintf(msg, sizeof msg,
                      "Falcon: no valid packet for %.3f ms (lost-device timeout %.3f ms) and the host sent it no "
                      "packet since the last one: the Falcon only answers what it receives — write() every tick "
                      "while Inactive or Active, including the tick of activate()",
                      static_cast<double>(now - health_.last_valid_ns) * 1e-6, cfg_.io.lost_timeout_s * 1e3);
        return enter_fault(HapticResult::DeviceLost, msg, now);
      }
      std::snprintf(msg, sizeof msg,
                    "Falcon: no valid packet for %.3f ms (lost-device timeout %.3f ms): unplugged, powered off, "
                    "or sending garbage (%llu bad packets, %llu discarded bytes)",
                    static_cast<double>(now - health_.last_valid_ns) * 1e-6, cfg_.io.lost_timeout_s * 1e3,
                    static_cast<unsigned long long>(health_.bad_packets),
                    static_cast<unsigned long long>(health_.discarded_bytes));
      return enter_fault(HapticResult::DeviceLost, msg, now);
    }
  }
  out.stamp_ns = health_.last_valid_ns;
  out.fresh = fresh;
  out.position_m = fp::kinematic_to_device(position_kin_);
  out.velocity_mps = velocity_;
  out.orientation = Eigen::Quaterniond::Identity();
  out.angular_velocity_rps = Vec3::Zero();
  out.buttons = buttons_;
  out.homed = all_homed();
  out.health = health_;
  return HapticResult::Ok;
}

bool FalconDevice::forces_allowed() const {
  return state_ == HapticState::Active && have_position_ && (all_homed() || !cfg_.homing.required);
}

fp::HostPacket FalconDevice::idle_packet() const {
  fp::HostPacket p;
  const bool homing = cfg_.homing.required && !all_homed();
  p.homing = homing;
  p.leds = homing ? fp::kLedRed : fp::kLedGreen;
  return p;
}

HapticResult FalconDevice::send(const fp::HostPacket& p) {
  const fp::PacketBytes bytes = fp::encode(p);
  const hal::FtdiIoResult r = link_.write(bytes);
  if (r.status != LinkStatus::Ok) {
    state_ = HapticState::Fault;
    error_ = std::string("Falcon: USB write failed: ") + link_.last_error();
    return r.status == LinkStatus::Disconnected ? HapticResult::DeviceLost : HapticResult::IoError;
  }
  last_sent_ = p;
  ++packets_sent_since_valid_;
  if (r.bytes != bytes.size()) return HapticResult::IoError;  // a torn packet; the framer on the far side resyncs
  return HapticResult::Ok;
}

HapticResult FalconDevice::write(Nanoseconds now, const hal::HapticCommand& command) {
  if (state_ == HapticState::Fault) return HapticResult::DeviceLost;
  if (state_ != HapticState::Inactive && state_ != HapticState::Active) return HapticResult::WrongState;
  fp::HostPacket p = idle_packet();
  HapticResult result = HapticResult::Ok;
  if (!command.force_n.allFinite() || !command.torque_nm.allFinite()) {
    result = HapticResult::InvalidCommand;  // zero force goes out instead
  } else if (forces_allowed()) {
    const Vec3 cap(cfg_.max_force_xy_n, cfg_.max_force_xy_n, cfg_.max_force_z_n);
    const Vec3 force = command.force_n.cwiseMax(-cap).cwiseMin(cap);
    Vec3 torque;
    if (fp::force_to_joint_torque(position_kin_, force, torque) == fp::KinStatus::Ok) {
      bool saturated = false;
      p.motor = fp::torque_to_motor_commands(torque, &saturated);
      if (saturated) ++health_.saturated_writes;
    } else {
      ++health_.kinematics_failures;  // near a singularity: no force rather than a wild one
    }
  }
  (void)now;
  const HapticResult s = send(p);
  return s != HapticResult::Ok ? s : result;
}

}  // namespace vf2::drivers::falcon
