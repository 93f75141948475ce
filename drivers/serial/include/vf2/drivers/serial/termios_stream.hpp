#pragma once
// ByteStream over a POSIX terminal device with termios: pseudo-terminals (/dev/pts/N), socat links
// (`socat pty,link=/tmp/ttyV0,raw pty,link=/tmp/ttyV1,raw`) and, if wanted, real ttys.
// Raw 8N1, no flow control (neither RTS/CTS nor XON/XOFF), CLOCAL (no modem lines needed), non-blocking
// with ppoll() for the timeouts. A pty carries bytes at memory speed: the baud rate is set but has
// no effect there, so anything that needs line timing models it (MockDenso does).
#include <memory>
#include <string>

#include "vf2/hal/byte_stream.hpp"

namespace vf2::drivers::serial {

// true for 9600, 19200, 38400, 57600, 115200 (the rates the vf2 link supports).
[[nodiscard]] bool supported_baud(std::uint32_t baud);

class TermiosStream final : public hal::ByteStream {
 public:
  TermiosStream(std::string path, std::uint32_t baud);
  // Wraps an already-open descriptor (e.g. a pty master from openpty); takes ownership. open()
  // succeeds while the descriptor is valid; close() closes it for good.
  static std::unique_ptr<TermiosStream> adopt(int fd, std::string name);
  ~TermiosStream() override;

  hal::StreamError open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return fd_ >= 0; }
  hal::IoResult read(std::span<std::uint8_t> buf, hal::Nanoseconds timeout) override;
  hal::IoResult write(std::span<const std::uint8_t> data, hal::Nanoseconds timeout) override;
  void discard_input() override;
  [[nodiscard]] std::string_view description() const override { return description_; }
  [[nodiscard]] std::string_view detail() const override { return detail_; }
  [[nodiscard]] int fd() const { return fd_; }

 private:
  hal::StreamError fail(hal::StreamError e, const std::string& what, int err);
  std::string path_;
  std::uint32_t baud_;
  int fd_ = -1;
  bool adopted_ = false;
  std::string description_;
  std::string detail_;
};

}  // namespace vf2::drivers::serial
