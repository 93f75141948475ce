#pragma once
// A bidirectional byte stream (a serial link): what the DENSO link and its mock talk through.
//
// Backends: drivers/serial (libserialport for real UARTs, termios for pseudo-terminals and
// socat-bridged links) and MemoryBytePipe below (an in-memory pair for lockstep tests).
// Every call returns at once or after at most `timeout`; errors are values, never exceptions.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "vf2/hal/clock.hpp"

namespace vf2::hal {

enum class StreamError : std::uint8_t {
  Ok = 0,
  NotOpen,          // read/write before open() or after close()
  OpenFailed,       // the port could not be opened or configured (see detail())
  Disconnected,     // the device went away (USB unplugged, pty master closed, pipe disconnected)
  IoError,          // any other OS error (see detail())
  InvalidArgument,  // e.g. an unsupported baud rate
};
[[nodiscard]] constexpr const char* to_string(StreamError e) {
  switch (e) {
    case StreamError::Ok: return "ok";
    case StreamError::NotOpen: return "stream not open";
    case StreamError::OpenFailed: return "open failed";
    case StreamError::Disconnected: return "disconnected";
    case StreamError::IoError: return "I/O error";
    case StreamError::InvalidArgument: return "invalid argument";
  }
  return "unknown";
}

struct IoResult {
  std::size_t bytes = 0;  // transferred; 0 with Ok = nothing available / no room within the timeout
  StreamError error = StreamError::Ok;
  [[nodiscard]] bool ok() const { return error == StreamError::Ok; }
};

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  ByteStream() = default;
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  virtual StreamError open() = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;
  // Reads up to buf.size() bytes; waits at most `timeout` for the first one (0 = never waits).
  virtual IoResult read(std::span<std::uint8_t> buf, Nanoseconds timeout) = 0;
  // Writes up to data.size() bytes; may write fewer when the output buffer is full (waits at most
  // `timeout` for room). The caller keeps the rest and retries.
  virtual IoResult write(std::span<const std::uint8_t> data, Nanoseconds timeout) = 0;
  // Discards bytes received but not yet read.
  virtual void discard_input() = 0;
  // What the stream is ("/dev/ttyUSB0 @ 38400 8N1", "memory pipe host end"), and the OS detail of
  // the last error ("" when none). Stable storage owned by the stream.
  [[nodiscard]] virtual std::string_view description() const = 0;
  [[nodiscard]] virtual std::string_view detail() const = 0;
};

// A fixed-capacity single-threaded byte FIFO (no allocation).
template <std::size_t Capacity>
class ByteFifo {
 public:
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] std::size_t room() const { return Capacity - count_; }
  std::size_t push(std::span<const std::uint8_t> in) {
    std::size_t n = 0;
    for (; n < in.size() && count_ < Capacity; ++n) {
      data_[(head_ + count_) % Capacity] = in[n];
      ++count_;
    }
    return n;
  }
  std::size_t pop(std::span<std::uint8_t> out) {
    std::size_t n = 0;
    for (; n < out.size() && count_ > 0; ++n) {
      out[n] = data_[head_];
      head_ = (head_ + 1) % Capacity;
      --count_;
    }
    return n;
  }
  void clear() { head_ = 0; count_ = 0; }

 private:
  std::array<std::uint8_t, Capacity> data_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

// Two connected in-memory ends, like the two sides of a null-modem cable, for lockstep tests
// (single thread: the test calls the host and the device alternately). No wire timing here — the
// device mock models the line's baud rate itself. `set_connected(false)` is a pulled cable: both
// ends report Disconnected and lose what was in flight, and open() fails until reconnected.
class MemoryBytePipe {
 public:
  static constexpr std::size_t kCapacity = 8192;  // per direction

  class End final : public ByteStream {
   public:
    StreamError open() override;
    void close() override { open_ = false; }
    [[nodiscard]] bool is_open() const override { return open_; }
    IoResult read(std::span<std::uint8_t> buf, Nanoseconds timeout) override;
    IoResult write(std::span<const std::uint8_t> data, Nanoseconds timeout) override;
    void discard_input() override;
    [[nodiscard]] std::string_view description() const override { return name_; }
    [[nodiscard]] std::string_view detail() const override { return detail_; }

   private:
    friend class MemoryBytePipe;
    End(MemoryBytePipe& pipe, bool host, std::string_view name) : pipe_(pipe), host_(host), name_(name) {}
    MemoryBytePipe& pipe_;
    bool host_;
    bool open_ = false;
    std::string_view name_;
    std::string_view detail_;
  };

  MemoryBytePipe() = default;
  MemoryBytePipe(const MemoryBytePipe&) = delete;
  MemoryBytePipe& operator=(const MemoryBytePipe&) = delete;

  End& host() { return host_end_; }
  End& device() { return device_end_; }
  void set_connected(bool connected);
  [[nodiscard]] bool connected() const { return connected_; }

 private:
  ByteFifo<kCapacity> to_device_;
  ByteFifo<kCapacity> to_host_;
  bool connected_ = true;
  End host_end_{*this, true, "memory pipe (host end)"};
  End device_end_{*this, false, "memory pipe (device end)"};
};

}  // namespace vf2::hal
