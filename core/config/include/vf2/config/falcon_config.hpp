#pragma once
// [falcon] — the Novint Falcon driver's configuration (drivers/falcon). Times in seconds inside;
// the TOML keys carry their unit (`_ms`, `_kgf`) because that is how technicians think of them.
#include <cstdint>
#include <string>

namespace vf2::config {

class Section;

struct FalconHomingConfig {
  bool required = true;  // no position-based force until all three motors report homed
};

struct FalconIoConfig {
  double lost_timeout_s = 0.002;        // no valid packet for this long → device lost
  double probe_timeout_s = 0.050;       // waiting for a runtime packet to tell if firmware runs
  double handshake_timeout_s = 0.100;   // bootloader reply to 0A 43 0D
  std::int64_t handshake_attempts = 5;  // per load attempt
  double echo_timeout_s = 0.200;        // echo of one firmware chunk
  std::int64_t load_attempts = 3;       // whole-procedure retries after an echo mismatch/timeout
  std::int64_t chunk_bytes = 64;        // firmware bytes per write ("small writes")
  std::int64_t usb_read_timeout_ms = 1; // libftdi1 bulk-read bound (real hardware only)
  // Plausibility: an encoder that moved more than this per millisecond since the last accepted
  // packet is rejected unless the next packet confirms it (the protocol has no checksum). 0 = off.
  // It must let through every grip motion the force limiter calls physical
  // (haptic.max_device_speed_m_per_s): see falcon_min_counts_per_ms() and the validator's rule.
  // 280 covers 3 m/s everywhere in the ±40 mm workspace (needs 225) with 24 % margin.
  std::int64_t max_counts_per_ms = 280;
};

// The largest encoder rate per grip speed anywhere in the Falcon's verified workspace (the ±40 mm cube
// around the device origin that the driver reports as its workspace, drivers/falcon/README.md), in
// counts per metre: max over the cube and the three legs of ‖∂θ1_i/∂p‖ / (rad per count)
// = 1/(a·|sin θ3·sin(θ1 − θ2)|·rad per count). Computed from the delta kinematics (hal/falcon_kinematics):
// 74,495.98 counts/m at the device point (25.2, −4.8, −40.0) mm, rounded up; at the device origin it is
// 28,623. A test in tests/drivers_falcon recomputes it from the inverse kinematics by finite differences.
// (Beyond the cube the legs approach their singularities and counts per metre grow without bound: no
// finite threshold covers the whole mechanical reach; the ball of 45 mm, where the edge motion (4.29)
// starts, needs 88,850.) A constant because vf2::config depends on the core only, not on the hal.
inline constexpr double kFalconMaxCountsPerMetre = 74496.0;
inline constexpr double kFalconPacketPeriodS = 1e-3;  // the plausibility bound is per millisecond

// The smallest falcon.io.max_counts_per_ms that accepts a grip moving at `max_grip_speed_m_per_s` in the
// worst direction at the worst point of the workspace: ceil(K·v·1 ms + 1), the + 1 count because two
// rounded encoder readings differ by up to one count more than the motion between them.
[[nodiscard]] std::int64_t falcon_min_counts_per_ms(double max_grip_speed_m_per_s);

struct FalconConfig {
  std::string device = "usb";  // "usb" (libftdi1) or "fd:N" (an inherited socketpair: descriptor_spec.hpp)
  std::string serial_number;  // "" = the first Falcon found
  std::string firmware_path;  // "" = none configured (only works if firmware already runs)
  FalconHomingConfig homing;
  FalconIoConfig io;
  double max_force_xy_n = 0.7 * 9.80665;  // capacity of the Falcon, Fig. 5.10 (0.7 kgf)
  double max_force_z_n = 1.8 * 9.80665;   // 1.8 kgf
  double velocity_cutoff_hz = 50.0;       // low-pass of the differentiated position
};

// Reads [falcon] (the section may be absent: every key has a default). Diagnostics go to `s`;
// calls s.finish(), so a misspelt key is reported.
[[nodiscard]] FalconConfig read_falcon(Section& s);

}  // namespace vf2::config
