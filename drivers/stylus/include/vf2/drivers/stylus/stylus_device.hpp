#pragma once
// StylusDevice: a 6-DOF stylus behind hal::HapticDevice, over a byte stream speaking
// hal/stylus_protocol.hpp (byte layout: hal/mocks/STYLUS_PROTOCOL.md). The device streams its state;
// the host sends one force frame per write(). Lifecycle: configure() opens the stream (Inactive);
// activate() allows forces; no state frame within `lost_timeout` of the last one (or of the
// activation) is DeviceLost (Fault); deactivate() sends zero force (Active → Inactive; Inactive/Fault →
// Unconfigured, stream closed). No homing: positions are absolute. Non-blocking, no allocation.
#include <cstdint>

#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/haptic_device.hpp"
#include "vf2/hal/stylus_protocol.hpp"

namespace vf2::drivers::stylus {

struct StylusConfig {
  hal::Nanoseconds lost_timeout = 50 * hal::kNsPerMs;
  Vec3 max_force_n = Vec3::Constant(3.3);   // per axis (a Phantom Omni's peak force)
  Vec3 workspace_min_m = Vec3(-0.08, -0.06, -0.035);
  Vec3 workspace_max_m = Vec3(0.08, 0.06, 0.035);
};

class StylusDevice final : public hal::HapticDevice {
 public:
  StylusDevice(hal::ByteStream& stream, const StylusConfig& config = {});

  [[nodiscard]] hal::HapticCapabilities capabilities() const override;
  [[nodiscard]] hal::HapticState state() const override { return state_; }
  hal::HapticResult configure(hal::Nanoseconds now) override;
  hal::HapticResult activate(hal::Nanoseconds now) override;
  hal::HapticResult read(hal::Nanoseconds now, hal::HapticSample& out) override;
  hal::HapticResult write(hal::Nanoseconds now, const hal::HapticCommand& command) override;
  hal::HapticResult deactivate(hal::Nanoseconds now) override;
  [[nodiscard]] const char* last_error() const override { return error_; }

 private:
  hal::HapticResult fail(hal::HapticResult r, const char* why);
  void drain(hal::Nanoseconds now);

  hal::ByteStream& stream_;
  StylusConfig cfg_;
  hal::HapticState state_ = hal::HapticState::Unconfigured;
  hal::stylus::Framer<hal::stylus::kStateBytes> framer_{hal::stylus::kStateType};
  hal::stylus::StylusState last_{};
  bool have_state_ = false;
  bool fresh_ = false;
  hal::Nanoseconds watch_since_ = 0;  // last valid frame, or the activation
  hal::HapticHealth health_{};
  std::uint8_t seq_ = 0;
  const char* error_ = "";
};

}  // namespace vf2::drivers::stylus
