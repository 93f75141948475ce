#include "vf2/config/falcon_config.hpp"

#include <cmath>

#include "vf2/config/descriptor_spec.hpp"
#include "vf2/config/reader.hpp"

namespace vf2::config {

std::int64_t falcon_min_counts_per_ms(double max_grip_speed_m_per_s) {
  // 1e-9 absorbs the rounding of K·v·T when it lands on an integer (no extra count for it).
  return static_cast<std::int64_t>(
      std::ceil(kFalconMaxCountsPerMetre * max_grip_speed_m_per_s * kFalconPacketPeriodS + 1.0 - 1e-9));
}

FalconConfig read_falcon(Section& s) {
  FalconConfig c;
  c.serial_number = s.string({"serial_number", "", "USB serial number of the Falcon to open; empty = the first found "
                                                   "(VID 0x0403, PID 0xCB48)"}, "");
  c.firmware_path = s.string({"firmware_path", "", "path of the Falcon firmware image from Novint's driver/SDK "
                                                   "install (not shipped with vf2); loaded after power-up"}, "");
  c.device = s.string({"device", "", "how the Falcon's FTDI byte stream is reached: usb (libftdi1, the real device) or "
                                     "fd:N (an inherited socketpair end: a mock Falcon in another process, "
                                     "`vf2hil mock-falcon --fd N`)"}, "usb");
  if (c.device != "usb" && inherited_fd(c.device) < 0) {
    s.error("device", "expected usb or fd:N with a descriptor number N from " + std::to_string(kMinInheritedFd) + " to " +
                          std::to_string(kMaxInheritedFd),
            "\"" + c.device + "\"");
    c.device = "usb";
  }
  if (c.serial_number.size() > 64) s.error("serial_number", "longer than 64 characters", c.serial_number);

  Section homing = s.sub({"homing", "", "homing of the three motors"});
  c.homing.required = homing.boolean({"required", "", "no position-based force until all motors are homed"}, true);
  homing.finish();

  Section io = s.sub({"io", "", "USB I/O timing and firmware-loader retries"});
  const auto ms = [&](std::string_view key, double def_ms, double lo, double hi, std::string_view doc) {
    return io.number({key, "ms", doc}, def_ms, Range{lo, hi}) * 1e-3;
  };
  c.io.lost_timeout_s = ms("lost_timeout_ms", 2.0, 0.5, 100.0, "no valid packet for this long = device lost");
  c.io.probe_timeout_s = ms("probe_timeout_ms", 50.0, 2.0, 5000.0, "wait for a runtime packet when probing firmware");
  c.io.handshake_timeout_s = ms("handshake_timeout_ms", 100.0, 5.0, 5000.0, "bootloader handshake reply timeout");
  c.io.echo_timeout_s = ms("echo_timeout_ms", 200.0, 5.0, 5000.0, "firmware chunk echo timeout");
  c.io.handshake_attempts = io.integer({"handshake_attempts", "", "handshake tries per load attempt"}, 5, Range{1, 50});
  c.io.load_attempts = io.integer({"load_attempts", "", "whole firmware-load tries"}, 3, Range{1, 20});
  c.io.chunk_bytes = io.integer({"chunk_bytes", "bytes", "firmware bytes per write"}, 64, Range{1, 4096});
  c.io.usb_read_timeout_ms =
      io.integer({"usb_read_timeout_ms", "ms", "libftdi1 bulk-read timeout (bounds one read call)"}, 1, Range{1, 100});
  c.io.max_counts_per_ms = io.integer({"max_counts_per_ms", "counts/ms",
                                      "largest plausible encoder step per ms; must accept haptic.max_device_speed_m_per_s "
                                      "everywhere in the ±40 mm workspace (74,496 counts/m at the worst point: 3 m/s "
                                      "needs 225; 280 accepts 3.74 m/s); 0 = off"},
                                     280, Range{0, 32767});
  io.finish();

  Section force = s.sub({"force", "", "force capacity used to clamp commands"});
  c.max_force_xy_n = force.number({"max_xy_kgf", "kgf", "per-axis clamp on X and Y (thesis Fig. 5.10: 0.7 kgf)"}, 0.7,
                                  Range{0.0, 1.0, true, false}) * kKgfToN;
  c.max_force_z_n = force.number({"max_z_kgf", "kgf", "clamp on Z (thesis Fig. 5.10: 1.8 kgf)"}, 1.8,
                                 Range{0.0, 2.5, true, false}) * kKgfToN;
  force.finish();

  c.velocity_cutoff_hz = s.number({"velocity_cutoff_hz", "Hz", "low-pass cutoff of the velocity estimate"}, 50.0,
                                  Range{1.0, 500.0});
  s.finish();
  return c;
}

}  // namespace vf2::config
