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
  std::int64_t max_counts_per_ms = 64;
};

struct FalconConfig {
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
