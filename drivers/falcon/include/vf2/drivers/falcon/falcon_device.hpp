#pragma once
// FalconDevice: the Novint Falcon behind hal::HapticDevice.
//
// Lifecycle: configure() opens the link, reads the firmware file (if configured) and runs the
// FirmwareLoader until the firmware answers (Pending meanwhile); activate() allows forces;
// read()/write() once per tick (host-driven: the firmware answers every packet we send);
// deactivate() sends zero force (Active → Inactive; Inactive/Fault → Unconfigured, link closed).
// The runtime must keep ticking read()/write() while Inactive too: a Falcon that hears nothing
// sends nothing, and silence for io.lost_timeout_s is reported as DeviceLost (with a message that
// says so when the host itself sent nothing: a runtime that skips write() on the activation tick
// loses the device 2 ms later).
//
// Homing: until all three homed flags are set the homing bit is sent and the red LED is lit,
// and no force is commanded (the position is relative until then); afterwards green LED.
// Position: device frame of falcon_kinematics.hpp (x right, y up, z toward the operator, origin
// mid-workspace), metres. Force: newtons in the same frame, clamped per axis to the capacity.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vf2/config/falcon_config.hpp"
#include "vf2/drivers/falcon/firmware_loader.hpp"
#include "vf2/hal/falcon_protocol.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/hal/haptic_device.hpp"

namespace vf2::drivers::falcon {

class FalconDevice final : public hal::HapticDevice {
 public:
  FalconDevice(hal::FtdiLink& link, config::FalconConfig config);

  [[nodiscard]] hal::HapticCapabilities capabilities() const override;
  [[nodiscard]] hal::HapticState state() const override { return state_; }
  hal::HapticResult configure(hal::Nanoseconds now) override;
  hal::HapticResult activate(hal::Nanoseconds now) override;
  hal::HapticResult read(hal::Nanoseconds now, hal::HapticSample& out) override;
  hal::HapticResult write(hal::Nanoseconds now, const hal::HapticCommand& command) override;
  hal::HapticResult deactivate(hal::Nanoseconds now) override;
  [[nodiscard]] const char* last_error() const override { return error_.c_str(); }

  // Falcon specifics, for diagnostics and tests.
  [[nodiscard]] bool all_homed() const { return homed_ == hal::falcon::kAllMotorsHomed; }
  [[nodiscard]] const hal::falcon::HostPacket& last_sent() const { return last_sent_; }
  [[nodiscard]] const std::array<std::int16_t, 3>& encoders() const { return encoders_; }
  [[nodiscard]] const FirmwareLoader& loader() const { return loader_; }
  [[nodiscard]] bool firmware_uploaded() const { return firmware_uploaded_; }
  [[nodiscard]] hal::Nanoseconds lost_at() const { return lost_at_; }

 private:
  hal::HapticResult enter_fault(hal::HapticResult why, std::string message, hal::Nanoseconds now);
  hal::HapticResult drain(hal::Nanoseconds now, bool& fresh);
  [[nodiscard]] bool plausible(const hal::falcon::DevicePacket& p, hal::Nanoseconds now);
  void on_packet(const hal::falcon::DevicePacket& p, hal::Nanoseconds now);
  hal::HapticResult send(const hal::falcon::HostPacket& p);
  [[nodiscard]] bool forces_allowed() const;
  [[nodiscard]] hal::falcon::HostPacket idle_packet() const;

  hal::FtdiLink& link_;
  config::FalconConfig cfg_;
  FirmwareLoader loader_;
  hal::HapticState state_ = hal::HapticState::Unconfigured;
  std::string error_;
  std::vector<std::uint8_t> firmware_;
  bool firmware_uploaded_ = false;

  hal::falcon::PacketFramer framer_;
  std::uint64_t decode_failures_ = 0;     // framed but malformed
  std::uint64_t implausible_packets_ = 0; // well-formed but an impossible encoder jump
  bool have_rejected_ = false;
  hal::falcon::DevicePacket rejected_;    // the last implausible packet (a confirmation re-anchors)
  std::array<std::int16_t, 3> encoders_{0, 0, 0};
  std::uint8_t buttons_ = 0;
  std::uint8_t homed_ = 0;
  Vec3 position_kin_;            // last FK solution (also the next FK seed)
  Vec3 velocity_ = Vec3::Zero();
  hal::Nanoseconds last_packet_ns_ = 0;
  std::uint64_t packets_sent_since_valid_ = 0;  // host packets since the last valid reply (0: we were silent)
  bool have_position_ = false;
  hal::HapticHealth health_;
  hal::Nanoseconds lost_at_ = -1;
  hal::falcon::HostPacket last_sent_;
};

}  // namespace vf2::drivers::falcon
