#pragma once
// MockFalcon: a simulated Novint Falcon on the device end of an in-memory FtdiWire. It speaks
// the real byte protocols — the bootloader handshake and per-byte echo of the firmware upload,
// then the 16-byte runtime packets — so the real driver (drivers/falcon) runs against it down to
// its bytes. Its grip is moved by a script or by an external caller (the operator model); the
// grip position becomes encoder counts through the inverse kinematics, and the commanded motor
// torques act on the grip through the Jacobian (cartesian_force() is what a simulated operator
// feels). Faults: drop, delay, corrupt, truncate bytes; failed handshakes; echo mismatches;
// unplug/replug (a replug is a power cycle: the firmware is gone again).
//
// step(now) processes every unit the host has written and releases replies that are due.
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "vf2/core/types.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/hal/falcon_protocol.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/mocks/wire_signal.hpp"

namespace vf2::mocks {

struct MockFalconFaults {
  // Device → host bytes.
  double drop_probability = 0.0;     // per byte
  double corrupt_probability = 0.0;  // per byte: one random bit flipped (the result may still decode)
  std::uint32_t drop_next_bytes = 0;
  std::uint32_t corrupt_next_bytes = 0;     // bit 0x20 flipped: never a valid packet byte
  std::uint32_t truncate_next_replies = 0;  // runtime replies cut to truncate_keep_bytes
  std::uint32_t truncate_keep_bytes = 9;
  std::uint32_t skip_next_replies = 0;      // runtime packets answered with nothing (late packets)
  hal::Nanoseconds reply_delay_ns = 0;      // every outgoing byte held this long
  // Bootloader.
  std::uint32_t ignore_next_handshakes = 0;  // handshake requests left unanswered
  std::int64_t echo_mismatch_at_byte = -1;   // image byte index whose echo is corrupted …
  std::uint32_t echo_mismatch_loads = 0;     // … in this many uploads
};

struct MockFalconConfig {
  std::vector<std::uint8_t> firmware;  // the image the bootloader expects (size and content); must be non-empty
  bool firmware_running = false;       // start as if the firmware were already loaded
  Vec3 grip_position_m = Vec3::Zero(); // device frame (see falcon_kinematics.hpp)
  // Where each motor's index mark is passed during homing: the grip pulled out toward the user.
  Vec3 homing_index_m{0.0, 0.0, 0.030};
  double baud_tolerance = 0.03;        // bytes sent at a rate further off than this are garbage
  std::uint64_t seed = 0x5EED;         // for probabilistic faults (deterministic runs)
};

class MockFalcon {
 public:
  enum class Phase : std::uint8_t {
    Unplugged,
    Bootloader,     // waiting for the handshake at 9600 baud
    Handshaken,     // waiting for the sync byte at the load rate
    Loading,        // echoing image bytes
    Running,        // firmware runs: runtime packets
    Crashed,        // the uploaded image was not the expected one: silent until reset (DTR)
  };

  MockFalcon(hal::FtdiWire& wire, MockFalconConfig config);

  void step(hal::Nanoseconds now);

  // --- the grip ---
  // Moves the grip (device frame). A point the mechanism cannot reach is refused (false) and the
  // grip stays where it was — as a real grip stops at its end stops.
  bool set_grip_position(const Vec3& p_device);
  void set_script(std::function<Vec3(hal::Nanoseconds)> script) { script_ = std::move(script); }
  [[nodiscard]] const Vec3& grip_position() const { return grip_; }
  void set_buttons(std::uint8_t bits) { buttons_ = static_cast<std::uint8_t>(bits & hal::falcon::kButtonMask); }
  // Force the commanded motor torques exert on the grip (device frame, N); zero unless running.
  [[nodiscard]] Vec3 cartesian_force() const;
  [[nodiscard]] const std::array<std::int16_t, 3>& motor_commands() const { return motor_; }
  [[nodiscard]] std::uint8_t leds() const { return leds_; }
  [[nodiscard]] bool homing_requested() const { return homing_; }
  [[nodiscard]] std::uint8_t homed_mask() const { return homed_; }
  // Encoder counts as the firmware would report them now (relative until homed).
  [[nodiscard]] std::array<std::int16_t, 3> reported_encoders() const;

  // --- faults ---
  MockFalconFaults& faults() { return faults_; }
  void inject_bytes(std::span<const std::uint8_t> raw, hal::Nanoseconds now);  // raw bytes to the host
  void unplug();
  void replug(hal::Nanoseconds now);

  // --- observation ---
  [[nodiscard]] Phase phase() const { return phase_; }
  [[nodiscard]] std::uint64_t host_packets() const { return host_packets_; }
  [[nodiscard]] std::uint64_t bad_host_packets() const { return bad_host_packets_; }
  [[nodiscard]] std::uint64_t garbled_bytes() const { return garbled_bytes_; }
  [[nodiscard]] std::uint64_t handshakes_answered() const { return handshakes_answered_; }
  [[nodiscard]] std::uint64_t uploads_completed() const { return uploads_completed_; }
  [[nodiscard]] std::size_t image_bytes_received() const { return image_index_; }
  // What crossed the USB wire, at the step that decoded / sent the packet: a host packet with any motor
  // command non-zero (level true) or all zero (the zero-force packet); the device packets' first grip
  // button (0x1, the sim's dead-man).
  [[nodiscard]] const WireSignal& wire_force() const { return rx_force_; }
  [[nodiscard]] const WireSignal& wire_button1() const { return tx_button1_; }

 private:
  bool rate_matches(std::uint32_t actual, std::uint32_t expected) const;
  void on_unit(const hal::FtdiWireUnit& u, hal::Nanoseconds now);
  void on_runtime_byte(std::uint8_t b, hal::Nanoseconds now);
  void start_firmware();
  void reset_to_bootloader();
  void update_homing();
  void emit(std::span<const std::uint8_t> bytes, hal::Nanoseconds now);
  void release(hal::Nanoseconds now);
  bool chance(double p);
  [[nodiscard]] std::array<std::int32_t, 3> true_counts() const;

  hal::FtdiWire& wire_;
  MockFalconConfig cfg_;
  MockFalconFaults faults_;
  std::function<Vec3(hal::Nanoseconds)> script_;
  Phase phase_ = Phase::Bootloader;
  Vec3 grip_ = Vec3::Zero();
  std::uint8_t buttons_ = 0;
  std::array<std::int16_t, 3> motor_{0, 0, 0};
  std::uint8_t leds_ = 0;
  bool homing_ = false;
  std::uint8_t homed_ = 0;
  std::array<std::int32_t, 3> count_offset_{0, 0, 0};  // firmware counter = true − offset until homed
  std::array<std::int32_t, 3> index_counts_{0, 0, 0};
  std::array<std::int32_t, 3> last_counts_{0, 0, 0};
  std::array<std::uint8_t, 3> handshake_window_{0, 0, 0};
  std::size_t image_index_ = 0;
  bool image_matches_ = true;
  bool corrupt_this_upload_ = false;
  hal::falcon::PacketFramer framer_;
  // Bytes on their way to the host (held for reply_delay_ns): a fixed ring allocated at construction,
  // so stepping the mock never allocates (the sim board's steady-state loop is allocation-free).
  struct OutByte {
    hal::Nanoseconds due = 0;
    std::uint8_t byte = 0;
  };
  static constexpr std::size_t kOutboxCapacity = 8192;
  std::vector<OutByte> outbox_;
  std::size_t outbox_head_ = 0, outbox_size_ = 0;
  std::uint64_t outbox_overflows_ = 0;  // bytes lost because the ring was full (counted, like a full FIFO)
  void outbox_push(hal::Nanoseconds due, std::uint8_t b);
  std::uint64_t rng_;
  std::uint64_t host_packets_ = 0;
  WireSignal rx_force_, tx_button1_;
  std::uint64_t bad_host_packets_ = 0;
  std::uint64_t garbled_bytes_ = 0;
  std::uint64_t handshakes_answered_ = 0;
  std::uint64_t uploads_completed_ = 0;
};

}  // namespace vf2::mocks
