#include "vf2/drivers/falcon/firmware_loader.hpp"

#include <array>
#include <cmath>
#include <cstdio>

namespace vf2::drivers::falcon {

namespace fp = vf2::hal::falcon;
using hal::LinkStatus;
using hal::Nanoseconds;

namespace {
Nanoseconds seconds_to_ns(double s) { return static_cast<Nanoseconds>(std::llround(s * 1e9)); }
std::string hex2(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFFU);
  return buf;
}
constexpr Nanoseconds kProbeResendNs = hal::kNsPerMs;  // host-driven: one packet per millisecond
}  // namespace

void FirmwareLoader::start(std::span<const std::uint8_t> image, std::string image_origin, Nanoseconds now) {
  image_.assign(image.begin(), image.end());
  origin_ = std::move(image_origin);
  attempt_ = 0;
  handshake_tries_total_ = 0;
  image_pos_ = 0;
  attempt_errors_.clear();
  error_.clear();
  failure_ = hal::HapticResult::Ok;
  verifying_ = false;
  rx_.clear();
  rx_.reserve(64);
  if (!set_runtime_mode()) return;
  framer_.reset();
  stage_ = Stage::Probe;
  deadline_ = now + seconds_to_ns(io_.probe_timeout_s);
  next_probe_ = now;
}

bool FirmwareLoader::ok(LinkStatus s, const char* what) {
  if (s == LinkStatus::Ok) return true;
  fail(s == LinkStatus::Disconnected ? hal::HapticResult::DeviceLost : hal::HapticResult::IoError,
       std::string("Falcon firmware loader: ") + what + " failed: " + hal::to_string(s) + " (" + link_.last_error() +
           ")");
  return false;
}

LoaderOutcome FirmwareLoader::fail(hal::HapticResult kind, std::string message) {
  stage_ = Stage::Failed;
  failure_ = kind;
  error_ = std::move(message);
  return LoaderOutcome::Failed;
}

bool FirmwareLoader::set_runtime_mode() {
  return ok(link_.set_line_8n1(), "set 8N1") && ok(link_.set_flow_control_none(), "disable flow control") &&
         ok(link_.set_latency_timer(fp::boot::kRuntimeLatencyMs), "latency timer 1 ms") &&
         ok(link_.set_baud_rate(fp::boot::kRuntimeBaud), "baud 1456312") &&
         ok(link_.purge(hal::FtdiPurge::Both), "purge");
}

bool FirmwareLoader::send_probe_packet(Nanoseconds now) {
  fp::HostPacket zero;  // no force, no homing, LEDs off
  const fp::PacketBytes bytes = fp::encode(zero);
  const hal::FtdiIoResult r = link_.write(bytes);
  if (!ok(r.status, "probe write")) return false;
  next_probe_ = now + kProbeResendNs;
  return true;
}

LoaderOutcome FirmwareLoader::step(Nanoseconds now) {
  switch (stage_) {
    case Stage::Idle: return fail(hal::HapticResult::WrongState, "Falcon firmware loader: step() before start()");
    case Stage::Probe: return step_probe(now);
    case Stage::Reset: begin_reset(now); return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
    case Stage::Handshake: return step_handshake(now);
    case Stage::Sync: return step_sync(now);
    case Stage::Upload: return step_upload(now);
    case Stage::Done: return verifying_ ? LoaderOutcome::Loaded : LoaderOutcome::AlreadyRunning;
    case Stage::Failed: return LoaderOutcome::Failed;
  }
  return LoaderOutcome::Failed;
}

LoaderOutcome FirmwareLoader::step_probe(Nanoseconds now) {
  std::array<std::uint8_t, 64> buf{};
  for (int guard = 0; guard < 64; ++guard) {  // bounded drain
    const hal::FtdiIoResult r = link_.read(buf);
    if (!ok(r.status, "probe read")) return LoaderOutcome::Failed;
    if (r.bytes == 0) break;
    for (std::size_t i = 0; i < r.bytes; ++i) {
      if (!framer_.push(buf[i])) continue;
      fp::DevicePacket p;
      if (fp::decode(framer_.frame(), p) == fp::PacketError::Ok) {
        probe_packet_ = p;
        stage_ = Stage::Done;
        return verifying_ ? LoaderOutcome::Loaded : LoaderOutcome::AlreadyRunning;
      }
    }
  }
  if (now >= deadline_) {
    if (verifying_) {
      attempt_failed("the firmware did not answer after the upload", now);
      return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
    }
    if (image_.empty()) {
      return fail(hal::HapticResult::FirmwareMissing,
                  "the Falcon's firmware is not running (it lives in RAM and must be loaded after every power-up) "
                  "and no firmware image is configured: set [falcon] firmware_path to the Falcon firmware image "
                  "from Novint's driver/SDK installation (vf2 does not ship it), e.g. "
                  "/etc/vf2/falcon_firmware.bin, readable by the controller's user");
    }
    stage_ = Stage::Reset;
    begin_reset(now);
    return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
  }
  if (now >= next_probe_ && !send_probe_packet(now)) return LoaderOutcome::Failed;
  return LoaderOutcome::Pending;
}

void FirmwareLoader::begin_reset(Nanoseconds now, bool new_attempt) {
  if (!(ok(link_.purge(hal::FtdiPurge::Both), "purge") &&
        ok(link_.set_latency_timer(fp::boot::kBootLatencyMs), "latency timer 16 ms") &&
        ok(link_.set_baud_rate(fp::boot::kHandshakeBaud), "baud 9600") && ok(link_.set_line_8n1(), "set 8N1") &&
        ok(link_.set_flow_control_none(), "disable flow control") && ok(link_.set_rts(false), "RTS low") &&
        ok(link_.set_dtr(false), "DTR low") && ok(link_.set_dtr(true), "DTR high")))
    return;
  if (new_attempt) handshake_try_ = 0;
  send_handshake(now);
}

void FirmwareLoader::send_handshake(Nanoseconds now) {
  ++handshake_try_;
  ++handshake_tries_total_;
  rx_.clear();
  const hal::FtdiIoResult r = link_.write(fp::boot::kHandshakeRequest);
  if (!ok(r.status, "handshake write")) return;
  stage_ = Stage::Handshake;
  deadline_ = now + seconds_to_ns(io_.handshake_timeout_s);
}

bool FirmwareLoader::read_into(std::vector<std::uint8_t>& rx, std::size_t want) {
  std::array<std::uint8_t, 64> buf{};
  while (rx.size() < want) {
    const std::size_t room = std::min(buf.size(), want - rx.size());
    const hal::FtdiIoResult r = link_.read(std::span<std::uint8_t>(buf.data(), room));
    if (!ok(r.status, "read")) return false;
    if (r.bytes == 0) break;
    rx.insert(rx.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.bytes));
  }
  return true;
}

LoaderOutcome FirmwareLoader::step_handshake(Nanoseconds now) {
  const std::size_t want = fp::boot::kHandshakeReply.size();
  if (!read_into(rx_, want)) return LoaderOutcome::Failed;
  std::string why;
  if (rx_.size() == want) {
    if (std::equal(rx_.begin(), rx_.end(), fp::boot::kHandshakeReply.begin())) {
      if (!(ok(link_.set_dtr(false), "DTR low") && ok(link_.set_baud_divisor(fp::boot::kLoadBaudDivisor), "divisor 0x15")))
        return LoaderOutcome::Failed;
      rx_.clear();
      const std::uint8_t sync = fp::boot::kSyncByte;
      if (!ok(link_.write(std::span<const std::uint8_t>(&sync, 1)).status, "sync write")) return LoaderOutcome::Failed;
      stage_ = Stage::Sync;
      deadline_ = now + seconds_to_ns(io_.echo_timeout_s);
      return LoaderOutcome::Pending;
    }
    why = "wrong handshake reply";
  } else if (now >= deadline_) {
    why = "no handshake reply within " + std::to_string(std::lround(io_.handshake_timeout_s * 1e3)) + " ms";
  } else {
    return LoaderOutcome::Pending;
  }
  if (handshake_try_ < io_.handshake_attempts) {
    begin_reset(now, /*new_attempt=*/false);  // a fresh reset pulse, then the handshake again
    return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
  }
  attempt_failed(why + " after " + std::to_string(handshake_try_) + " handshake tries (0A 43 0D → 0A 44 2C 0D)", now);
  return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
}

LoaderOutcome FirmwareLoader::step_sync(Nanoseconds now) {
  if (!read_into(rx_, 1)) return LoaderOutcome::Failed;
  if (rx_.size() == 1) {
    if (rx_[0] != fp::boot::kSyncByte) {
      attempt_failed("sync byte 0x41 echoed as " + hex2(rx_[0]), now);
      return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
    }
    image_pos_ = 0;
    chunk_end_ = 0;
    send_next_chunk(now);
    return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
  }
  if (now >= deadline_) {
    attempt_failed("no echo of the sync byte 0x41", now);
    return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
  }
  return LoaderOutcome::Pending;
}

void FirmwareLoader::send_next_chunk(Nanoseconds now) {
  chunk_end_ = std::min(image_.size(), image_pos_ + static_cast<std::size_t>(io_.chunk_bytes));
  chunk_sent_ = image_pos_;
  rx_.clear();
  stage_ = Stage::Upload;
  deadline_ = now + seconds_to_ns(io_.echo_timeout_s);
}

LoaderOutcome FirmwareLoader::step_upload(Nanoseconds now) {
  // Push what the link accepts of the chunk in flight.
  if (chunk_sent_ < chunk_end_) {
    const hal::FtdiIoResult w =
        link_.write(std::span<const std::uint8_t>(image_.data() + chunk_sent_, chunk_end_ - chunk_sent_));
    if (!ok(w.status, "firmware write")) return LoaderOutcome::Failed;
    chunk_sent_ += w.bytes;
  }
  const std::size_t before = rx_.size();
  if (!read_into(rx_, chunk_sent_ - image_pos_)) return LoaderOutcome::Failed;
  for (std::size_t k = before; k < rx_.size(); ++k) {
    const std::size_t at = image_pos_ + k;
    if (rx_[k] != image_[at]) {
      attempt_failed("echo mismatch at image byte " + std::to_string(at) + ": sent " + hex2(image_[at]) + ", got " +
                         hex2(rx_[k]),
                     now);
      return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
    }
  }
  if (rx_.size() == chunk_end_ - image_pos_ && chunk_sent_ == chunk_end_) {
    image_pos_ = chunk_end_;
    if (image_pos_ == image_.size()) {
      if (!set_runtime_mode()) return LoaderOutcome::Failed;
      framer_.reset();
      verifying_ = true;
      stage_ = Stage::Probe;
      deadline_ = now + seconds_to_ns(io_.probe_timeout_s);
      next_probe_ = now;
      return step_probe(now);
    }
    send_next_chunk(now);
    return LoaderOutcome::Pending;
  }
  if (now >= deadline_) {
    attempt_failed("no echo for image bytes " + std::to_string(image_pos_ + rx_.size()) + ".." +
                       std::to_string(chunk_end_ - 1) + " within " +
                       std::to_string(std::lround(io_.echo_timeout_s * 1e3)) + " ms",
                   now);
    return stage_ == Stage::Failed ? LoaderOutcome::Failed : LoaderOutcome::Pending;
  }
  return LoaderOutcome::Pending;
}

void FirmwareLoader::attempt_failed(std::string why, Nanoseconds now) {
  ++attempt_;
  attempt_errors_.push_back(std::move(why));
  if (attempt_ < io_.load_attempts) {
    verifying_ = false;
    stage_ = Stage::Reset;
    begin_reset(now);
    return;
  }
  std::string msg = "Falcon firmware load failed after " + std::to_string(attempt_) + " attempt(s) with image " +
                    origin_ + " (" + std::to_string(image_.size()) + " bytes):";
  for (std::size_t i = 0; i < attempt_errors_.size(); ++i)
    msg += " [" + std::to_string(i + 1) + "] " + attempt_errors_[i] + ";";
  msg += " check that the file is the Falcon firmware image and that the USB cable and power supply are sound";
  fail(hal::HapticResult::FirmwareLoadFailed, std::move(msg));
}

}  // namespace vf2::drivers::falcon
