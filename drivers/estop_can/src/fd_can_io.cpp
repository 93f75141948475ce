#include "vf2/drivers/estop_can/fd_can_io.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "vf2/drivers/estop_can/linux_can_frame.hpp"

namespace vf2::drivers::estop_can {

void ErrorText::set_errno(const char* call, int err, const char* hint) {
  std::snprintf(text, sizeof text, "%s failed: %s (errno %d)%s", call, std::strerror(err), err, hint);
}

void ErrorText::set(const char* message) { std::snprintf(text, sizeof text, "%s", message); }

hal::Nanoseconds monotonic_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<hal::Nanoseconds>(ts.tv_sec) * hal::kNsPerSec + ts.tv_nsec;
}

FdRead read_can_frame(int fd, hal::Nanoseconds timeout, hal::CanFrame& out, int& err) {
  if (timeout > 0) {
    pollfd p{fd, POLLIN, 0};
    timespec ts{static_cast<time_t>(timeout / hal::kNsPerSec), static_cast<long>(timeout % hal::kNsPerSec)};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r < 0) {
      err = errno;
      return err == EINTR ? FdRead::Nothing : FdRead::Failed;
    }
    if (r == 0) return FdRead::Nothing;
  }
  struct can_frame raw;
  const ssize_t n = recv(fd, &raw, sizeof raw, MSG_DONTWAIT);
  if (n < 0) {
    err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) return FdRead::Nothing;
    if (err == ECONNRESET || err == ENETDOWN || err == ENODEV) return FdRead::Closed;
    return FdRead::Failed;
  }
  if (n == 0) return FdRead::Closed;  // the peer closed its end (SOCK_SEQPACKET)
  if (static_cast<std::size_t>(n) != sizeof raw) return FdRead::Malformed;
  return from_linux(raw, out) ? FdRead::Frame : FdRead::Malformed;
}

bool write_can_frame(int fd, const hal::CanFrame& f, hal::CanChannelStats& stats, int& err) {
  const struct can_frame raw = to_linux(f);
  const ssize_t n = send(fd, &raw, sizeof raw, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof raw)) {
    ++stats.tx_frames;
    return true;
  }
  ++stats.tx_failed;
  err = n < 0 ? errno : EMSGSIZE;
  return false;
}

bool tx_queue_full(int err) { return err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS; }

}  // namespace vf2::drivers::estop_can
