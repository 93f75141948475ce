// LibSerialPortStream — see libserialport_stream.hpp.
#include "vf2/drivers/serial/libserialport_stream.hpp"

#include <libserialport.h>

#include <cerrno>
#include <cstring>

namespace vf2::drivers::serial {

namespace {
unsigned int to_ms_ceil(hal::Nanoseconds ns) {
  if (ns <= 0) return 0;
  return static_cast<unsigned int>((ns + hal::kNsPerMs - 1) / hal::kNsPerMs);
}
}  // namespace

LibSerialPortStream::LibSerialPortStream(std::string port_name, std::uint32_t baud)
    : name_(std::move(port_name)),
      baud_(baud),
      description_(name_ + " @ " + std::to_string(baud) + " 8N1 (libserialport)") {}

LibSerialPortStream::~LibSerialPortStream() { close(); }

hal::StreamError LibSerialPortStream::fail(hal::StreamError e, const std::string& what) {
  char* msg = sp_last_error_message();
  detail_ = name_ + ": " + what + (msg != nullptr ? std::string(": ") + msg : std::string());
  if (msg != nullptr) sp_free_error_message(msg);
  return e;
}

hal::StreamError LibSerialPortStream::io_failure(const char* what) {
  // libserialport reports OS failures as SP_ERR_FAIL with errno set: a vanished device is a disconnect.
  const int err = errno;
  const bool gone = err == EIO || err == ENXIO || err == ENODEV || err == EBADF;
  return fail(gone ? hal::StreamError::Disconnected : hal::StreamError::IoError, what);
}

hal::StreamError LibSerialPortStream::open() {
  if (port_ != nullptr) return hal::StreamError::Ok;
  if (sp_get_port_by_name(name_.c_str(), &port_) != SP_OK) {
    port_ = nullptr;
    return fail(hal::StreamError::OpenFailed, "no such serial port");
  }
  if (sp_open(port_, SP_MODE_READ_WRITE) != SP_OK) {
    const hal::StreamError e = fail(hal::StreamError::OpenFailed, "open");
    sp_free_port(port_);
    port_ = nullptr;
    return e;
  }
  const bool configured = sp_set_baudrate(port_, static_cast<int>(baud_)) == SP_OK && sp_set_bits(port_, 8) == SP_OK &&
                          sp_set_parity(port_, SP_PARITY_NONE) == SP_OK && sp_set_stopbits(port_, 1) == SP_OK &&
                          sp_set_flowcontrol(port_, SP_FLOWCONTROL_NONE) == SP_OK;
  if (!configured) {
    const hal::StreamError e = fail(hal::StreamError::OpenFailed, "configure 8N1 @ " + std::to_string(baud_));
    sp_close(port_);
    sp_free_port(port_);
    port_ = nullptr;
    return e;
  }
  sp_flush(port_, SP_BUF_BOTH);
  detail_.clear();
  return hal::StreamError::Ok;
}

void LibSerialPortStream::close() {
  if (port_ == nullptr) return;
  sp_close(port_);
  sp_free_port(port_);
  port_ = nullptr;
}

hal::IoResult LibSerialPortStream::read(std::span<std::uint8_t> buf, hal::Nanoseconds timeout) {
  if (port_ == nullptr) return {0, hal::StreamError::NotOpen};
  if (buf.empty()) return {};
  // sp_blocking_read_next returns as soon as any byte is there; its timeout 0 would mean "forever".
  const sp_return r = timeout > 0 ? sp_blocking_read_next(port_, buf.data(), buf.size(), to_ms_ceil(timeout))
                                  : sp_nonblocking_read(port_, buf.data(), buf.size());
  if (r >= 0) return {static_cast<std::size_t>(r), hal::StreamError::Ok};
  return {0, io_failure("read")};
}

hal::IoResult LibSerialPortStream::write(std::span<const std::uint8_t> data, hal::Nanoseconds timeout) {
  if (port_ == nullptr) return {0, hal::StreamError::NotOpen};
  if (data.empty()) return {};
  const sp_return r = timeout > 0 ? sp_blocking_write(port_, data.data(), data.size(), to_ms_ceil(timeout))
                                  : sp_nonblocking_write(port_, data.data(), data.size());
  if (r >= 0) return {static_cast<std::size_t>(r), hal::StreamError::Ok};
  return {0, io_failure("write")};
}

void LibSerialPortStream::discard_input() {
  if (port_ != nullptr) sp_flush(port_, SP_BUF_INPUT);
}

}  // namespace vf2::drivers::serial
