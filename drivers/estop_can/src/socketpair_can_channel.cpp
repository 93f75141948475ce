#include "vf2/drivers/estop_can/socketpair_can_channel.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace vf2::drivers::estop_can {

using hal::CanStatus;

SocketpairCanChannel::~SocketpairCanChannel() { close(); }

CanStatus SocketpairCanChannel::create_pair(SocketpairCanChannel& a, SocketpairCanChannel& b) {
  a.close();
  b.close();
  int fds[2] = {-1, -1};
  if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) {
    const int err = errno;
    a.error_.set_errno("socketpair(AF_UNIX, SOCK_SEQPACKET)", err);
    b.error_.set_errno("socketpair(AF_UNIX, SOCK_SEQPACKET)", err);
    return CanStatus::SystemError;
  }
  a.fd_ = fds[0];
  b.fd_ = fds[1];
  a.filter_.reset_bus_state();
  b.filter_.reset_bus_state();
  a.error_.set("no error");
  b.error_.set("no error");
  return CanStatus::Ok;
}

CanStatus SocketpairCanChannel::open() {
  if (fd_ >= 0) return CanStatus::Ok;
  error_.set("socketpair CAN end is not connected: call SocketpairCanChannel::create_pair() first");
  return CanStatus::NotOpen;
}

void SocketpairCanChannel::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

CanStatus SocketpairCanChannel::send(const hal::CanFrame& frame) {
  if (fd_ < 0) {
    error_.set("send on a closed socketpair CAN channel");
    return CanStatus::NotOpen;
  }
  if (!hal::can_frame_valid(frame)) {
    ++stats_.tx_failed;
    error_.set("send: malformed frame (dlc > 8 or identifier out of range)");
    return CanStatus::InvalidArgument;
  }
  if (filter_.bus_state() == hal::CanBusState::BusOff && !frame.error()) {
    ++stats_.tx_failed;
    error_.set("send: the (emulated) CAN controller is bus-off");
    return CanStatus::BusOff;
  }
  int err = 0;
  if (write_can_frame(fd_, frame, err)) {
    ++stats_.tx_frames;
    return CanStatus::Ok;
  }
  ++stats_.tx_failed;
  error_.set_errno("send(socketpair CAN frame)", err);
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) return CanStatus::TxBufferFull;
  if (err == EPIPE || err == ECONNRESET || err == ENOTCONN) return CanStatus::Disconnected;
  return CanStatus::SystemError;
}

CanStatus SocketpairCanChannel::receive(hal::CanFrame& out, hal::Nanoseconds timeout) {
  if (fd_ < 0) {
    error_.set("receive on a closed socketpair CAN channel");
    return CanStatus::NotOpen;
  }
  const hal::Nanoseconds deadline = timeout > 0 ? monotonic_now() + timeout : 0;
  hal::Nanoseconds remaining = timeout;
  // Bounded: a frame the filter drops costs one loop; the deadline ends the wait either way.
  for (int budget = 0; budget < 1024; ++budget) {
    hal::CanFrame f;
    int err = 0;
    switch (read_can_frame(fd_, remaining, f, err)) {
      case FdRead::Frame:
        if (filter_.admit(f, stats_) == hal::CanSoftwareFilter::Verdict::Deliver) {
          out = f;
          return CanStatus::Ok;
        }
        break;
      case FdRead::Malformed: ++stats_.rx_malformed; break;
      case FdRead::Nothing: return CanStatus::Timeout;
      case FdRead::Closed:
        error_.set("socketpair CAN peer closed its end");
        return CanStatus::Disconnected;
      case FdRead::Failed:
        error_.set_errno("recv(socketpair CAN frame)", err);
        return CanStatus::SystemError;
    }
    if (timeout > 0) {
      remaining = deadline - monotonic_now();
      if (remaining <= 0) remaining = 0;
    }
  }
  return CanStatus::Timeout;
}

CanStatus SocketpairCanChannel::set_filters(std::span<const hal::CanFilter> filters) {
  const CanStatus s = filter_.set_filters(filters);
  if (s != CanStatus::Ok) error_.set("set_filters: more than kCanMaxFilters (16) filters");
  return s;
}

CanStatus SocketpairCanChannel::set_error_mask(std::uint32_t error_classes) {
  filter_.set_error_mask(error_classes);
  return CanStatus::Ok;
}

}  // namespace vf2::drivers::estop_can
