#include "vf2/drivers/estop_can/socketpair_can_channel.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

namespace vf2::drivers::estop_can {

using hal::CanStatus;

SocketpairCanChannel::~SocketpairCanChannel() {
  close();
  if (inherited_fd_ >= 0) ::close(inherited_fd_);
}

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

bool SocketpairCanChannel::adopt(int fd) {
  int type = 0;
  socklen_t len = sizeof type;
  if (fd < 0 || ::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_SEQPACKET) {
    error_.set("not a SOCK_SEQPACKET socket: cannot be a socketpair CAN end");
    return false;
  }
  close();
  if (inherited_fd_ >= 0 && inherited_fd_ != fd) ::close(inherited_fd_);
  inherited_fd_ = -1;
  fd_ = fd;
  filter_.reset_bus_state();
  error_.set("no error");
  return true;
}

bool SocketpairCanChannel::adopt_inherited(int fd) {
  if (!adopt(fd)) return false;
  inherited_fd_ = fd;
  (void)::fcntl(fd, F_SETFD, FD_CLOEXEC);  // not passed on to what the daemon might start
  return true;
}

CanStatus SocketpairCanChannel::open() {
  if (fd_ < 0 && inherited_fd_ >= 0) {
    pollfd p{inherited_fd_, static_cast<short>(POLLRDHUP), 0};
    if (::poll(&p, 1, 0) < 0 || (p.revents & (POLLHUP | POLLRDHUP | POLLERR | POLLNVAL)) != 0) {
      char text[160];
      std::snprintf(text, sizeof text, "the process on the other end of fd:%d (the safety node's socketpair) has closed it",
                    inherited_fd_);
      error_.set(text);
      return CanStatus::Disconnected;
    }
    fd_ = inherited_fd_;
    filter_.reset_bus_state();
    error_.set("no error");
  }
  if (fd_ >= 0) return CanStatus::Ok;
  error_.set("socketpair CAN end is not connected: call SocketpairCanChannel::create_pair() first");
  return CanStatus::NotOpen;
}

void SocketpairCanChannel::close() {
  if (fd_ >= 0 && fd_ != inherited_fd_) ::close(fd_);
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
  if (write_can_frame(fd_, frame, stats_, err)) return CanStatus::Ok;
  error_.set_errno("send(socketpair CAN frame)", err);
  if (tx_queue_full(err)) return CanStatus::TxBufferFull;
  if (err == EPIPE || err == ECONNRESET || err == ENOTCONN) return CanStatus::Disconnected;
  return CanStatus::SystemError;
}

CanStatus SocketpairCanChannel::receive(hal::CanFrame& out, hal::Nanoseconds timeout) {
  if (fd_ < 0) {
    error_.set("receive on a closed socketpair CAN channel");
    return CanStatus::NotOpen;
  }
  int err = 0;
  // The kernel's filters, error mask and bus-off are emulated here (a frame dropped costs one loop).
  switch (receive_can_frame(fd_, timeout, stats_, out, err, [this](const hal::CanFrame& f) {
    return filter_.admit(f, stats_) == hal::CanSoftwareFilter::Verdict::Deliver;
  })) {
    case FdReceive::Delivered: return CanStatus::Ok;
    case FdReceive::Timeout: return CanStatus::Timeout;
    case FdReceive::Closed:
      error_.set("socketpair CAN peer closed its end");
      return CanStatus::Disconnected;
    case FdReceive::Failed: break;
  }
  error_.set_errno("recv(socketpair CAN frame)", err);
  return CanStatus::SystemError;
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
