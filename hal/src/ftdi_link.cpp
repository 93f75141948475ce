#include "vf2/hal/ftdi_link.hpp"

namespace vf2::hal {

const char* to_string(LinkStatus s) {
  switch (s) {
    case LinkStatus::Ok: return "ok";
    case LinkStatus::NotOpen: return "link not open";
    case LinkStatus::NotFound: return "device not found";
    case LinkStatus::Disconnected: return "device disconnected";
    case LinkStatus::IoError: return "I/O error";
    case LinkStatus::InvalidArgument: return "invalid argument";
  }
  return "unknown";
}

FtdiWire::FtdiWire(std::size_t capacity_bytes) : to_device_(capacity_bytes), to_host_(capacity_bytes) {}

std::size_t FtdiWire::device_write(std::span<const std::uint8_t> data) {
  if (!plugged_) return 0;
  std::size_t n = 0;
  for (const std::uint8_t b : data) {
    if (!to_host_.push(b)) break;
    ++n;
  }
  return n;
}

void FtdiWire::unplug() {
  plugged_ = false;
  to_device_.clear();
  to_host_.clear();
}

void FtdiWire::replug() {
  if (plugged_) return;
  plugged_ = true;
  ++generation_;
  line_ = FtdiLineState{};  // a freshly enumerated chip comes up with its defaults
}

LinkStatus FtdiMemoryLink::open() {
  if (!wire_.plugged_) {
    error_ = "in-memory FTDI wire is unplugged";
    return LinkStatus::NotFound;
  }
  open_ = true;
  opened_generation_ = wire_.generation_;
  error_ = "";
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::usable() {
  if (!open_) {
    error_ = "link not open";
    return LinkStatus::NotOpen;
  }
  // A replugged wire is a new device: a handle from before the unplug stays dead, as with USB.
  if (!wire_.plugged_ || wire_.generation_ != opened_generation_) {
    error_ = "device unplugged";
    return LinkStatus::Disconnected;
  }
  return LinkStatus::Ok;
}

FtdiIoResult FtdiMemoryLink::read(std::span<std::uint8_t> out) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return {s, 0};
  std::size_t n = 0;
  while (n < out.size() && wire_.to_host_.pop(out[n])) ++n;
  return {LinkStatus::Ok, n};
}

FtdiIoResult FtdiMemoryLink::write(std::span<const std::uint8_t> data) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return {s, 0};
  std::size_t n = 0;
  for (const std::uint8_t b : data) {
    if (!wire_.to_device_.push(FtdiWireUnit{FtdiWireUnit::Kind::Byte, b, wire_.line_.baud})) break;
    ++n;
  }
  return {LinkStatus::Ok, n};
}

LinkStatus FtdiMemoryLink::set_baud_rate(std::uint32_t baud) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  if (baud < 183 || baud > 3'000'000) {  // FT232 range
    error_ = "baud rate outside 183..3,000,000";
    return LinkStatus::InvalidArgument;
  }
  wire_.line_.baud = baud;
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::set_baud_divisor(std::uint16_t divisor) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  if (divisor == 0) {
    error_ = "FTDI divisor 0";
    return LinkStatus::InvalidArgument;
  }
  wire_.line_.baud = ftdi_baud_from_divisor(divisor);
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::set_line_8n1() {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  wire_.line_.line_8n1 = true;
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::set_flow_control_none() {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  wire_.line_.flow_none = true;
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::set_dtr(bool high) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  if (high != wire_.line_.dtr) {
    const auto kind = high ? FtdiWireUnit::Kind::DtrRise : FtdiWireUnit::Kind::DtrFall;
    if (!wire_.to_device_.push(FtdiWireUnit{kind, 0, wire_.line_.baud})) {
      error_ = "in-memory wire full";
      return LinkStatus::IoError;
    }
  }
  wire_.line_.dtr = high;
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::set_rts(bool high) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  wire_.line_.rts = high;
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::set_latency_timer(std::uint8_t ms) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  if (ms == 0) {
    error_ = "latency timer must be 1..255 ms";
    return LinkStatus::InvalidArgument;
  }
  wire_.line_.latency_ms = ms;
  return LinkStatus::Ok;
}

LinkStatus FtdiMemoryLink::purge(FtdiPurge which) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  const auto bits = static_cast<std::uint8_t>(which);
  if ((bits & static_cast<std::uint8_t>(FtdiPurge::Receive)) != 0) wire_.to_host_.clear();
  if ((bits & static_cast<std::uint8_t>(FtdiPurge::Transmit)) != 0) wire_.to_device_.clear();
  ++wire_.line_.purges;
  return LinkStatus::Ok;
}

}  // namespace vf2::hal
