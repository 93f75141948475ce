#pragma once
// ByteStream over libserialport (real UARTs, USB-serial adapters): 8N1, the configured baud, no flow
// control, reads that return as soon as bytes arrive or the timeout passes.
#include <string>

#include "vf2/hal/byte_stream.hpp"

struct sp_port;

namespace vf2::drivers::serial {

class LibSerialPortStream final : public hal::ByteStream {
 public:
  LibSerialPortStream(std::string port_name, std::uint32_t baud);
  ~LibSerialPortStream() override;

  hal::StreamError open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return port_ != nullptr; }
  hal::IoResult read(std::span<std::uint8_t> buf, hal::Nanoseconds timeout) override;
  hal::IoResult write(std::span<const std::uint8_t> data, hal::Nanoseconds timeout) override;
  void discard_input() override;
  [[nodiscard]] std::string_view description() const override { return description_; }
  [[nodiscard]] std::string_view detail() const override { return detail_; }

 private:
  hal::StreamError fail(hal::StreamError e, const std::string& what);
  hal::StreamError io_failure(const char* what);
  std::string name_;
  std::uint32_t baud_;
  sp_port* port_ = nullptr;
  std::string description_;
  std::string detail_;
};

}  // namespace vf2::drivers::serial
