#pragma once
// The transport the Falcon driver speaks through: a non-blocking byte stream plus the FTDI
// controls its firmware loader needs (baud rate or raw divisor, 8N1, no flow control, DTR, RTS,
// latency timer, purge). Backends: the libftdi1 one in drivers/falcon (the real USB chip) and
// FtdiMemoryLink here — one end of an in-memory FtdiWire whose other end a mock (MockFalcon) holds.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace vf2::hal {

enum class LinkStatus : std::uint8_t {
  Ok = 0,
  NotOpen,          // call open() first
  NotFound,         // no matching device on the bus
  Disconnected,     // the device went away (unplugged): close and open again
  IoError,          // the backend reported an error (see last_error())
  InvalidArgument,  // a parameter the chip cannot take
};
[[nodiscard]] const char* to_string(LinkStatus s);

struct FtdiIoResult {
  LinkStatus status = LinkStatus::Ok;
  std::size_t bytes = 0;  // bytes read or accepted for sending
};

enum class FtdiPurge : std::uint8_t { Receive = 1, Transmit = 2, Both = 3 };

// FT232-class chips derive the baud rate from a 3 MHz clock: baud = 3 MHz / divisor.
inline constexpr std::uint32_t kFtdiDivisorClockHz = 3'000'000;
[[nodiscard]] constexpr std::uint32_t ftdi_baud_from_divisor(std::uint16_t divisor) {
  return divisor == 0 ? kFtdiDivisorClockHz : kFtdiDivisorClockHz / divisor;
}

class FtdiLink {
 public:
  virtual ~FtdiLink() = default;
  virtual LinkStatus open() = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;
  // Copies at most out.size() received bytes; never waits for more (0 bytes = nothing yet).
  virtual FtdiIoResult read(std::span<std::uint8_t> out) = 0;
  // Queues bytes for sending; may accept fewer than given (result.bytes) when the buffer is full.
  virtual FtdiIoResult write(std::span<const std::uint8_t> data) = 0;
  virtual LinkStatus set_baud_rate(std::uint32_t baud) = 0;
  virtual LinkStatus set_baud_divisor(std::uint16_t divisor) = 0;  // raw FTDI divisor (SIO_SET_BAUDRATE)
  virtual LinkStatus set_line_8n1() = 0;
  virtual LinkStatus set_flow_control_none() = 0;
  virtual LinkStatus set_dtr(bool high) = 0;
  virtual LinkStatus set_rts(bool high) = 0;
  virtual LinkStatus set_latency_timer(std::uint8_t ms) = 0;
  virtual LinkStatus purge(FtdiPurge which) = 0;
  // Human-readable cause of the last failure ("" when none).
  [[nodiscard]] virtual const char* last_error() const = 0;
};

// What the host has configured on the chip, as the device side of an FtdiWire sees it.
struct FtdiLineState {
  std::uint32_t baud = 9600;
  bool dtr = false;
  bool rts = false;
  std::uint8_t latency_ms = 16;
  bool line_8n1 = false;
  bool flow_none = false;
  std::uint32_t purges = 0;
};

// One unit on the host → device direction: a byte, or a DTR edge in its place in the stream
// (the bootloader reacts to DTR, so its ordering relative to bytes matters). Each unit carries
// the baud rate the host had set when it was written: a byte sent at the wrong rate is garbage.
struct FtdiWireUnit {
  enum class Kind : std::uint8_t { Byte, DtrRise, DtrFall } kind = Kind::Byte;
  std::uint8_t value = 0;
  std::uint32_t baud = 0;
};

// A fixed-capacity FIFO (allocated once at construction).
template <typename T>
class FixedQueue {
 public:
  explicit FixedQueue(std::size_t capacity) : buf_(capacity) {}
  [[nodiscard]] bool push(const T& v) {
    if (size_ == buf_.size()) return false;
    buf_[(head_ + size_) % buf_.size()] = v;
    ++size_;
    return true;
  }
  [[nodiscard]] bool pop(T& v) {
    if (size_ == 0) return false;
    v = buf_[head_];
    head_ = (head_ + 1) % buf_.size();
    --size_;
    return true;
  }
  void clear() { head_ = size_ = 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return buf_.size(); }

 private:
  std::vector<T> buf_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

// The in-memory "USB cable": two queues and the line state, plus plug/unplug.
class FtdiWire {
 public:
  explicit FtdiWire(std::size_t capacity_bytes = 8192);

  // --- device side (the mock) ---
  [[nodiscard]] bool device_read(FtdiWireUnit& unit) { return to_device_.pop(unit); }
  std::size_t device_write(std::span<const std::uint8_t> data);
  [[nodiscard]] const FtdiLineState& line() const { return line_; }
  [[nodiscard]] std::size_t pending_to_device() const { return to_device_.size(); }
  [[nodiscard]] std::size_t pending_to_host() const { return to_host_.size(); }

  // --- the cable ---
  void unplug();  // both queues lose their bytes; the host end reports Disconnected
  void replug();  // a fresh connection: the host must open() again
  [[nodiscard]] bool plugged() const { return plugged_; }
  [[nodiscard]] std::uint32_t generation() const { return generation_; }

 private:
  friend class FtdiMemoryLink;
  FixedQueue<FtdiWireUnit> to_device_;
  FixedQueue<std::uint8_t> to_host_;
  FtdiLineState line_;
  bool plugged_ = true;
  std::uint32_t generation_ = 0;
};

// Host end of an FtdiWire, behind the same FtdiLink interface as the libftdi1 backend.
class FtdiMemoryLink final : public FtdiLink {
 public:
  explicit FtdiMemoryLink(FtdiWire& wire) : wire_(wire) {}
  LinkStatus open() override;
  void close() override { open_ = false; }
  [[nodiscard]] bool is_open() const override { return open_; }
  FtdiIoResult read(std::span<std::uint8_t> out) override;
  FtdiIoResult write(std::span<const std::uint8_t> data) override;
  LinkStatus set_baud_rate(std::uint32_t baud) override;
  LinkStatus set_baud_divisor(std::uint16_t divisor) override;
  LinkStatus set_line_8n1() override;
  LinkStatus set_flow_control_none() override;
  LinkStatus set_dtr(bool high) override;
  LinkStatus set_rts(bool high) override;
  LinkStatus set_latency_timer(std::uint8_t ms) override;
  LinkStatus purge(FtdiPurge which) override;
  [[nodiscard]] const char* last_error() const override { return error_; }

 private:
  LinkStatus usable();
  FtdiWire& wire_;
  bool open_ = false;
  std::uint32_t opened_generation_ = 0;
  const char* error_ = "";
};

}  // namespace vf2::hal
