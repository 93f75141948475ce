#pragma once
// hal::FtdiLink on a real FTDI chip through libftdi1 (the Falcon's USB interface).
#include <cstdint>
#include <string>
#include <vector>

#include "vf2/hal/ftdi_link.hpp"

struct ftdi_context;

namespace vf2::drivers::falcon {

inline constexpr std::uint16_t kFalconUsbVendorId = 0x0403;
inline constexpr std::uint16_t kFalconUsbProductId = 0xCB48;
inline constexpr const char* kFalconUsbDescription = "FALCON HAPTIC";

struct LibFtdiOptions {
  std::uint16_t vendor_id = kFalconUsbVendorId;
  std::uint16_t product_id = kFalconUsbProductId;
  std::string serial_number;   // "" = first match
  int usb_read_timeout_ms = 1; // bounds one read() (the chip answers within its latency timer)
  int usb_write_timeout_ms = 10;
};

// One Falcon on the USB bus, as libftdi1's enumeration sees it (commissioning: `vf2ctl falcon list`).
struct FalconUsbDevice {
  std::string serial_number;  // "" when the string descriptor could not be read (permissions)
  std::string description;
  std::string manufacturer;
  int bus = 0, address = 0;
  std::string error;          // why the strings could not be read ("" = read)
};
// Every device with the given VID/PID. Init-time only (allocates, talks to libusb). On failure of the
// enumeration itself, returns nothing and sets `error`.
[[nodiscard]] std::vector<FalconUsbDevice> find_falcons(std::string& error, std::uint16_t vendor_id = kFalconUsbVendorId,
                                                        std::uint16_t product_id = kFalconUsbProductId);

class LibFtdiLink final : public hal::FtdiLink {
 public:
  explicit LibFtdiLink(LibFtdiOptions options);
  ~LibFtdiLink() override;
  LibFtdiLink(const LibFtdiLink&) = delete;
  LibFtdiLink& operator=(const LibFtdiLink&) = delete;

  hal::LinkStatus open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return ctx_ != nullptr; }
  hal::FtdiIoResult read(std::span<std::uint8_t> out) override;
  hal::FtdiIoResult write(std::span<const std::uint8_t> data) override;
  hal::LinkStatus set_baud_rate(std::uint32_t baud) override;
  hal::LinkStatus set_baud_divisor(std::uint16_t divisor) override;
  hal::LinkStatus set_line_8n1() override;
  hal::LinkStatus set_flow_control_none() override;
  hal::LinkStatus set_dtr(bool high) override;
  hal::LinkStatus set_rts(bool high) override;
  hal::LinkStatus set_latency_timer(std::uint8_t ms) override;
  hal::LinkStatus purge(hal::FtdiPurge which) override;
  [[nodiscard]] const char* last_error() const override { return error_.c_str(); }

 private:
  hal::LinkStatus check(int rc, const char* what);
  LibFtdiOptions options_;
  ftdi_context* ctx_ = nullptr;
  std::string error_;
};

}  // namespace vf2::drivers::falcon
