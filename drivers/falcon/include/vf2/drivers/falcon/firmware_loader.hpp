#pragma once
// The Falcon's firmware loader as a non-blocking state machine: step(now) does what can be done
// without waiting and returns Pending until it has an answer. Procedure (libnifalcon's facts):
//  1. probe: runtime line settings (1 ms latency, ≈1.456 Mbaud, 8N1, no flow control), purge,
//     send a zero-force packet (repeated every millisecond); a valid reply = firmware runs.
//  2. reset: purge, latency 16 ms, 9600 baud 8N1, no flow control, RTS low, DTR low, DTR high.
//  3. handshake: send 0A 43 0D, expect 0A 44 2C 0D (retried, each retry with a fresh reset).
//  4. DTR low, FTDI divisor 0x15 (≈142.9 kbaud); send 41, expect 41.
//  5. the image in small writes; every echoed byte must equal the byte sent (mismatch = failed).
//  6. latency 1 ms, ≈1.456 Mbaud, purge; probe again: the firmware must now answer.
// A failed attempt (handshake exhausted, echo mismatch or timeout, no answer after the upload)
// restarts from 2, up to io.load_attempts; then a final error names the cause of every attempt.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vf2/config/falcon_config.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/hal/falcon_protocol.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/hal/haptic_device.hpp"

namespace vf2::drivers::falcon {

enum class LoaderOutcome : std::uint8_t { Pending, AlreadyRunning, Loaded, Failed };

class FirmwareLoader {
 public:
  FirmwareLoader(hal::FtdiLink& link, const config::FalconIoConfig& io) : link_(link), io_(io) {}

  // `image` may be empty (no firmware configured): then only a running firmware succeeds.
  // `image_origin` names where the image came from, for messages.
  void start(std::span<const std::uint8_t> image, std::string image_origin, hal::Nanoseconds now);
  LoaderOutcome step(hal::Nanoseconds now);

  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] hal::HapticResult failure() const { return failure_; }
  [[nodiscard]] int attempts() const { return attempt_; }
  [[nodiscard]] int handshake_tries() const { return handshake_tries_total_; }
  [[nodiscard]] std::size_t bytes_uploaded() const { return image_pos_; }
  // The first valid packet seen by the probe (its encoders, buttons, homed flags).
  [[nodiscard]] const hal::falcon::DevicePacket& probe_packet() const { return probe_packet_; }

 private:
  enum class Stage : std::uint8_t {
    Idle, Probe, Reset, Handshake, Sync, Upload, Done, Failed,
  };
  bool ok(hal::LinkStatus s, const char* what);
  bool set_runtime_mode();
  bool send_probe_packet(hal::Nanoseconds now);
  void begin_reset(hal::Nanoseconds now, bool new_attempt = true);
  void send_handshake(hal::Nanoseconds now);
  void send_next_chunk(hal::Nanoseconds now);
  void attempt_failed(std::string why, hal::Nanoseconds now);
  LoaderOutcome fail(hal::HapticResult kind, std::string message);
  LoaderOutcome step_probe(hal::Nanoseconds now);
  LoaderOutcome step_handshake(hal::Nanoseconds now);
  LoaderOutcome step_sync(hal::Nanoseconds now);
  LoaderOutcome step_upload(hal::Nanoseconds now);
  bool read_into(std::vector<std::uint8_t>& rx, std::size_t want);

  hal::FtdiLink& link_;
  config::FalconIoConfig io_;
  std::vector<std::uint8_t> image_;
  std::string origin_;
  Stage stage_ = Stage::Idle;
  bool verifying_ = false;      // probing after an upload
  hal::Nanoseconds deadline_ = 0;
  hal::Nanoseconds next_probe_ = 0;
  int attempt_ = 0;
  int handshake_try_ = 0;
  int handshake_tries_total_ = 0;
  std::size_t image_pos_ = 0;     // bytes confirmed by their echo
  std::size_t chunk_end_ = 0;     // end of the chunk in flight
  std::size_t chunk_sent_ = 0;    // bytes of the chunk accepted by the link
  std::vector<std::uint8_t> rx_;
  std::vector<std::string> attempt_errors_;
  hal::falcon::PacketFramer framer_;
  hal::falcon::DevicePacket probe_packet_;
  std::string error_;
  hal::HapticResult failure_ = hal::HapticResult::Ok;
};

}  // namespace vf2::drivers::falcon
