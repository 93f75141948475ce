#pragma once
// hal::FtdiLink over an inherited file descriptor: one end of an AF_UNIX SOCK_SEQPACKET socketpair
// whose other end holds a mock Falcon in another process (`vf2hil mock-falcon --fd N CMD…`). It
// carries what the libftdi1 link carries over USB — the Falcon's byte stream in both directions, and
// in the host → device direction, in their place among the bytes, the FTDI controls the firmware
// loader sets (baud rate or raw divisor, 8N1, flow control, DTR, RTS, latency timer, purge). So the
// bridge_pc board, `vf2d --check` and the daemon run against a Falcon mock with the same driver
// (FalconDevice, FirmwareLoader) down to the bytes; only the transport differs.
//
// Wire format, one message per datagram: byte 0 the kind (FdFtdiKind), then its payload —
//   Data    'D' bytes…          (both directions; at most kFdFtdiMaxData bytes)
//   Baud    'B' u32 LE          Divisor 'V' u16 LE      Line8N1 'L'      FlowNone 'F'
//   Dtr     'T' u8 (0/1)        Rts     'R' u8 (0/1)    Latency 'A' u8 (ms)
//   Purge   'P' u8 (hal::FtdiPurge)
// The device side replays the controls on its in-memory FtdiWire in the same order, so a byte keeps
// the baud rate the host had set when it wrote it (MockFalcon refuses bytes sent at the wrong rate).
//
// Real time: read/write are non-blocking send/recv (MSG_DONTWAIT) into fixed buffers, no allocation.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "vf2/hal/ftdi_link.hpp"

namespace vf2::drivers::falcon {

enum class FdFtdiKind : std::uint8_t {
  Data = 'D',
  Baud = 'B',
  Divisor = 'V',
  Line8N1 = 'L',
  FlowNone = 'F',
  Dtr = 'T',
  Rts = 'R',
  Latency = 'A',
  Purge = 'P',
};
inline constexpr std::size_t kFdFtdiMaxData = 4096;              // data bytes per datagram
inline constexpr std::size_t kFdFtdiMaxMessage = 1 + kFdFtdiMaxData;

// One decoded message (what the device side replays).
struct FdFtdiMessage {
  FdFtdiKind kind = FdFtdiKind::Data;
  std::uint32_t value = 0;                     // Baud, Divisor, Dtr, Rts, Latency, Purge
  std::span<const std::uint8_t> data;          // Data: a view into the datagram
};
// Decodes one datagram; false (with the reason) when its kind is unknown or its size is wrong.
[[nodiscard]] bool decode_fd_ftdi(std::span<const std::uint8_t> datagram, FdFtdiMessage& out, const char*& why);
// Encodes a control message (every kind but Data) into `out`; returns its size.
std::size_t encode_fd_ftdi_control(FdFtdiKind kind, std::uint32_t value, std::span<std::uint8_t, 8> out);

// The device side's half (the mock's process): applies one message from the host to `chip`, the host
// end of the mock's in-memory wire, as the chip would have received it (bytes at the current rate).
void replay_fd_ftdi(const FdFtdiMessage& m, hal::FtdiLink& chip);

// Checks, without taking or changing it, that `fd` is an open AF_UNIX SOCK_SEQPACKET socket whose
// peer has not hung up (`vf2d --check`). `why` says what is wrong otherwise.
[[nodiscard]] bool check_inherited_seqpacket(int fd, std::string& why);

class FdFtdiLink final : public hal::FtdiLink {
 public:
  // Takes `fd` for its lifetime (closed by the destructor). close() only stops using it, so the
  // driver's close/open cycle (a lost device) finds it again while the peer is there.
  explicit FdFtdiLink(int fd);
  ~FdFtdiLink() override;
  FdFtdiLink(const FdFtdiLink&) = delete;
  FdFtdiLink& operator=(const FdFtdiLink&) = delete;

  hal::LinkStatus open() override;  // Ok while the peer is there; NotFound / Disconnected otherwise
  void close() override { open_ = false; }
  [[nodiscard]] bool is_open() const override { return open_; }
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
  [[nodiscard]] const char* last_error() const override { return error_.data(); }
  [[nodiscard]] int fd() const { return fd_; }

 private:
  hal::LinkStatus usable();
  hal::LinkStatus control(FdFtdiKind kind, std::uint32_t value);
  hal::LinkStatus fail_errno(const char* call, int err);
  void set_error(const char* text);
  int fd_ = -1;
  bool open_ = false;
  bool peer_gone_ = false;
  // The device → host bytes of the last datagram not yet handed out (a datagram is read whole).
  std::array<std::uint8_t, kFdFtdiMaxMessage> rx_{};
  std::size_t rx_begin_ = 0, rx_end_ = 0;
  std::array<std::uint8_t, kFdFtdiMaxMessage> tx_{};
  std::array<char, 256> error_{};
};

}  // namespace vf2::drivers::falcon
