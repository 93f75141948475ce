#include "vf2/drivers/falcon/libftdi_link.hpp"

#include <ftdi.h>
#include <libusb.h>

#include <cstdio>
#include <limits>

namespace vf2::drivers::falcon {

using hal::FtdiIoResult;
using hal::LinkStatus;

namespace {
std::string hex4(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%04X", v);
  return buf;
}
}  // namespace

std::vector<FalconUsbDevice> find_falcons(std::string& error, std::uint16_t vendor_id, std::uint16_t product_id) {
  std::vector<FalconUsbDevice> found;
  error.clear();
  ftdi_context* ctx = ftdi_new();
  if (ctx == nullptr) {
    error = "libftdi1: ftdi_new failed (out of memory or libusb init failed)";
    return found;
  }
  ftdi_device_list* list = nullptr;
  const int n = ftdi_usb_find_all(ctx, &list, vendor_id, product_id);
  if (n < 0) {
    error = std::string("libftdi1: USB enumeration failed: ") + ftdi_get_error_string(ctx);
  } else {
    for (ftdi_device_list* d = list; d != nullptr; d = d->next) {
      FalconUsbDevice dev;
      dev.bus = libusb_get_bus_number(d->dev);
      dev.address = libusb_get_device_address(d->dev);
      char manufacturer[128] = {}, description[128] = {}, serial[128] = {};
      if (ftdi_usb_get_strings(ctx, d->dev, manufacturer, sizeof manufacturer, description, sizeof description, serial,
                               sizeof serial) < 0) {
        dev.error = std::string("cannot read its strings: ") + ftdi_get_error_string(ctx) +
                    " (permissions: the udev rule for 0403:cb48 and the plugdev group)";
      }
      dev.serial_number = serial;
      dev.description = description;
      dev.manufacturer = manufacturer;
      found.push_back(dev);
    }
  }
  if (list != nullptr) ftdi_list_free(&list);
  ftdi_free(ctx);
  return found;
}

LibFtdiLink::LibFtdiLink(LibFtdiOptions options) : options_(std::move(options)) {}

LibFtdiLink::~LibFtdiLink() { close(); }

LinkStatus LibFtdiLink::open() {
  close();
  ctx_ = ftdi_new();
  if (ctx_ == nullptr) {
    error_ = "libftdi1: ftdi_new failed (out of memory or libusb init failed)";
    return LinkStatus::IoError;
  }
  const char* serial = options_.serial_number.empty() ? nullptr : options_.serial_number.c_str();
  const int rc = ftdi_usb_open_desc(ctx_, options_.vendor_id, options_.product_id, nullptr, serial);
  if (rc < 0) {
    const std::string who = "Novint Falcon (USB " + hex4(options_.vendor_id) + ":" + hex4(options_.product_id) +
                            (serial ? ", serial " + options_.serial_number : std::string()) + ")";
    if (rc == -3) {
      error_ = "no " + who + " found: check the cable and the power supply, and `lsusb`";
    } else {
      error_ = "cannot open " + who + ": " + ftdi_get_error_string(ctx_) +
               " (permissions: add a udev rule for 0403:cb48, or the ftdi_sio kernel driver holds it)";
    }
    ftdi_free(ctx_);
    ctx_ = nullptr;
    return rc == -3 ? LinkStatus::NotFound : LinkStatus::IoError;
  }
  ctx_->usb_read_timeout = options_.usb_read_timeout_ms;
  ctx_->usb_write_timeout = options_.usb_write_timeout_ms;
  error_.clear();
  return LinkStatus::Ok;
}

void LibFtdiLink::close() {
  if (ctx_ == nullptr) return;
  ftdi_usb_close(ctx_);
  ftdi_free(ctx_);
  ctx_ = nullptr;
}

LinkStatus LibFtdiLink::check(int rc, const char* what) {
  if (rc >= 0) return LinkStatus::Ok;
  error_ = std::string(what) + ": " + (ctx_ ? ftdi_get_error_string(ctx_) : "not open");
  // libftdi passes libusb's code through; -666 is its own "device unavailable".
  if (rc == LIBUSB_ERROR_NO_DEVICE || rc == -666) return LinkStatus::Disconnected;
  return LinkStatus::IoError;
}

FtdiIoResult LibFtdiLink::read(std::span<std::uint8_t> out) {
  if (ctx_ == nullptr) return {LinkStatus::NotOpen, 0};
  const auto size = static_cast<int>(std::min<std::size_t>(out.size(), std::numeric_limits<int>::max()));
  const int rc = ftdi_read_data(ctx_, out.data(), size);
  if (rc == LIBUSB_ERROR_TIMEOUT) return {LinkStatus::Ok, 0};
  if (rc < 0) return {check(rc, "ftdi_read_data"), 0};
  return {LinkStatus::Ok, static_cast<std::size_t>(rc)};
}

FtdiIoResult LibFtdiLink::write(std::span<const std::uint8_t> data) {
  if (ctx_ == nullptr) return {LinkStatus::NotOpen, 0};
  const auto size = static_cast<int>(std::min<std::size_t>(data.size(), std::numeric_limits<int>::max()));
  const int rc = ftdi_write_data(ctx_, data.data(), size);
  if (rc < 0) return {check(rc, "ftdi_write_data"), 0};
  return {LinkStatus::Ok, static_cast<std::size_t>(rc)};
}

LinkStatus LibFtdiLink::set_baud_rate(std::uint32_t baud) {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  if (baud > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) return LinkStatus::InvalidArgument;
  return check(ftdi_set_baudrate(ctx_, static_cast<int>(baud)), "ftdi_set_baudrate");
}

// The loader needs the exact divisor 0x15: written raw, as SIO_SET_BAUDRATE's value (index =
// the interface), rather than through ftdi_set_baudrate's rounding.
LinkStatus LibFtdiLink::set_baud_divisor(std::uint16_t divisor) {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  if (divisor == 0) return LinkStatus::InvalidArgument;
  // FTDI_DEVICE_OUT_REQTYPE, spelt out: the macro ORs two enum types (deprecated in C++20).
  constexpr auto kVendorDeviceOut = static_cast<std::uint8_t>(static_cast<int>(LIBUSB_REQUEST_TYPE_VENDOR) |
                                                              static_cast<int>(LIBUSB_RECIPIENT_DEVICE) |
                                                              static_cast<int>(LIBUSB_ENDPOINT_OUT));
  const int rc = libusb_control_transfer(ctx_->usb_dev, kVendorDeviceOut, SIO_SET_BAUDRATE_REQUEST, divisor,
                                         static_cast<std::uint16_t>(ctx_->index), nullptr, 0,
                                         static_cast<unsigned>(ctx_->usb_write_timeout));
  if (rc < 0) {
    error_ = std::string("SIO_SET_BAUDRATE (divisor): ") + libusb_error_name(rc);
    return rc == LIBUSB_ERROR_NO_DEVICE ? LinkStatus::Disconnected : LinkStatus::IoError;
  }
  ctx_->baudrate = static_cast<int>(hal::ftdi_baud_from_divisor(divisor));
  return LinkStatus::Ok;
}

LinkStatus LibFtdiLink::set_line_8n1() {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  return check(ftdi_set_line_property(ctx_, BITS_8, STOP_BIT_1, NONE), "ftdi_set_line_property");
}

LinkStatus LibFtdiLink::set_flow_control_none() {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  return check(ftdi_setflowctrl(ctx_, SIO_DISABLE_FLOW_CTRL), "ftdi_setflowctrl");
}

LinkStatus LibFtdiLink::set_dtr(bool high) {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  return check(ftdi_setdtr(ctx_, high ? 1 : 0), "ftdi_setdtr");
}

LinkStatus LibFtdiLink::set_rts(bool high) {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  return check(ftdi_setrts(ctx_, high ? 1 : 0), "ftdi_setrts");
}

LinkStatus LibFtdiLink::set_latency_timer(std::uint8_t ms) {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  if (ms == 0) return LinkStatus::InvalidArgument;
  return check(ftdi_set_latency_timer(ctx_, ms), "ftdi_set_latency_timer");
}

LinkStatus LibFtdiLink::purge(hal::FtdiPurge which) {
  if (ctx_ == nullptr) return LinkStatus::NotOpen;
  switch (which) {
    case hal::FtdiPurge::Receive: return check(ftdi_tciflush(ctx_), "ftdi_tciflush");
    case hal::FtdiPurge::Transmit: return check(ftdi_tcoflush(ctx_), "ftdi_tcoflush");
    case hal::FtdiPurge::Both: return check(ftdi_tcioflush(ctx_), "ftdi_tcioflush");
  }
  return LinkStatus::InvalidArgument;
}

}  // namespace vf2::drivers::falcon
