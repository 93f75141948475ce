#pragma once
// A CAN channel over one end of an AF_UNIX SOCK_SEQPACKET socketpair: each datagram is one
// `struct can_frame` (16 bytes), exactly what a CAN_RAW socket reads and writes. The receive side
// behaves like a kernel CAN socket (filters, error mask, bus-off from error frames) through
// hal::CanSoftwareFilter. For tests and HIL on machines without SocketCAN; real time (it waits
// in ppoll for the receive timeout). Closing one end reads as Disconnected at the other.
#include "vf2/drivers/estop_can/fd_can_io.hpp"
#include "vf2/hal/can_channel.hpp"

namespace vf2::drivers::estop_can {

class SocketpairCanChannel final : public hal::CanChannel {
 public:
  SocketpairCanChannel() = default;
  ~SocketpairCanChannel() override;
  SocketpairCanChannel(const SocketpairCanChannel&) = delete;
  SocketpairCanChannel& operator=(const SocketpairCanChannel&) = delete;

  // Connects `a` and `b` (closing whatever they had). Both are open on success.
  static hal::CanStatus create_pair(SocketpairCanChannel& a, SocketpairCanChannel& b);
  // Takes over one end created elsewhere (e.g. inherited across exec by a tool run under `vf2hil
  // mock-safety-node --exec`); true when `fd` is an AF_UNIX SOCK_SEQPACKET socket.
  bool adopt(int fd);
  // Takes an end inherited from the process that started this one for the channel's lifetime
  // (`[safety_io] interface = "fd:N"`, the bridge_pc board under `vf2hil mock-safety-node --fd N`):
  // close() only stops using it and open() takes it up again while the peer is there, so the device
  // keeper's close/reopen cycle after a loss works as with SocketCAN. The destructor closes it.
  bool adopt_inherited(int fd);

  // Ok if this end is connected (an inherited end: and its peer has not hung up); it cannot reconnect by itself.
  hal::CanStatus open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return fd_ >= 0; }
  hal::CanStatus send(const hal::CanFrame& frame) override;
  hal::CanStatus receive(hal::CanFrame& out, hal::Nanoseconds timeout) override;
  hal::CanStatus set_filters(std::span<const hal::CanFilter> filters) override;
  hal::CanStatus set_error_mask(std::uint32_t error_classes) override;
  [[nodiscard]] hal::CanBusState bus_state() const override { return filter_.bus_state(); }
  [[nodiscard]] const hal::CanChannelStats& stats() const override { return stats_; }
  [[nodiscard]] const char* last_error() const override { return error_.text; }
  [[nodiscard]] int fd() const { return fd_; }

 private:
  int fd_ = -1;
  int inherited_fd_ = -1;  // adopt_inherited(): kept across close()
  hal::CanSoftwareFilter filter_;
  hal::CanChannelStats stats_;
  ErrorText error_;
};

}  // namespace vf2::drivers::estop_can
