// TermiosStream — see termios_stream.hpp.
#include "vf2/drivers/serial/termios_stream.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace vf2::drivers::serial {

namespace {
bool baud_constant(std::uint32_t baud, speed_t& out) {
  switch (baud) {
    case 9'600: out = B9600; return true;
    case 19'200: out = B19200; return true;
    case 38'400: out = B38400; return true;
    case 57'600: out = B57600; return true;
    case 115'200: out = B115200; return true;
    default: return false;
  }
}

timespec to_timespec(hal::Nanoseconds ns) {
  if (ns < 0) ns = 0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / hal::kNsPerSec);
  ts.tv_nsec = static_cast<long>(ns % hal::kNsPerSec);
  return ts;
}

// Waits for `events` on fd for at most `timeout`; returns revents (0 on timeout), or -1 with errno.
int wait_for(int fd, short events, hal::Nanoseconds timeout) {
  pollfd p{fd, events, 0};
  const timespec ts = to_timespec(timeout);
  for (;;) {
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return -1;
    return r == 0 ? 0 : p.revents;
  }
}
}  // namespace

bool supported_baud(std::uint32_t baud) {
  speed_t s{};
  return baud_constant(baud, s);
}

TermiosStream::TermiosStream(std::string path, std::uint32_t baud)
    : path_(std::move(path)), baud_(baud), description_(path_ + " @ " + std::to_string(baud) + " 8N1 (termios)") {}

std::unique_ptr<TermiosStream> TermiosStream::adopt(int fd, std::string name) {
  auto s = std::make_unique<TermiosStream>(name, 0);
  s->fd_ = fd;
  s->adopted_ = true;
  s->description_ = name + " (adopted descriptor)";
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  return s;
}

TermiosStream::~TermiosStream() { close(); }

hal::StreamError TermiosStream::fail(hal::StreamError e, const std::string& what, int err) {
  detail_ = path_ + ": " + what + (err != 0 ? std::string(": ") + std::strerror(err) : std::string());
  return e;
}

hal::StreamError TermiosStream::open() {
  if (fd_ >= 0) return hal::StreamError::Ok;
  if (adopted_) return fail(hal::StreamError::OpenFailed, "adopted descriptor was closed", 0);
  speed_t speed{};
  if (!baud_constant(baud_, speed))
    return fail(hal::StreamError::InvalidArgument,
                "unsupported baud " + std::to_string(baud_) + " (9600, 19200, 38400, 57600, 115200)", 0);
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(hal::StreamError::OpenFailed, "open", errno);
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(hal::StreamError::OpenFailed, "not a terminal (tcgetattr)", err);
  }
  ::cfmakeraw(&t);                       // no echo, no CR/NL translation, no signals, 8 bit
  t.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;     // 8N1, ignore modem lines
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(hal::StreamError::OpenFailed, "tcsetattr", err);
  }
  ::tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  detail_.clear();
  return hal::StreamError::Ok;
}

void TermiosStream::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

hal::IoResult TermiosStream::read(std::span<std::uint8_t> buf, hal::Nanoseconds timeout) {
  if (fd_ < 0) return {0, hal::StreamError::NotOpen};
  if (buf.empty()) return {};
  const int ev = wait_for(fd_, POLLIN, timeout);
  if (ev < 0) return {0, fail(hal::StreamError::IoError, "ppoll", errno)};
  if (ev == 0) return {};
  const ssize_t n = ::read(fd_, buf.data(), buf.size());
  if (n > 0) return {static_cast<std::size_t>(n), hal::StreamError::Ok};
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return {};
  // n == 0 with POLLIN/POLLHUP: the other side hung up (pty master closed); EIO: the pty slave side
  // is gone (master reading) or the USB device vanished.
  if (n == 0 || errno == EIO || errno == ENXIO || errno == ENODEV)
    return {0, fail(hal::StreamError::Disconnected, "hang-up", n == 0 ? 0 : errno)};
  return {0, fail(hal::StreamError::IoError, "read", errno)};
}

hal::IoResult TermiosStream::write(std::span<const std::uint8_t> data, hal::Nanoseconds timeout) {
  if (fd_ < 0) return {0, hal::StreamError::NotOpen};
  if (data.empty()) return {};
  const int ev = wait_for(fd_, POLLOUT, timeout);
  if (ev < 0) return {0, fail(hal::StreamError::IoError, "ppoll", errno)};
  if (ev == 0) return {};
  if ((ev & (POLLHUP | POLLERR)) != 0 && (ev & POLLOUT) == 0)
    return {0, fail(hal::StreamError::Disconnected, "hang-up", 0)};
  const ssize_t n = ::write(fd_, data.data(), data.size());
  if (n >= 0) return {static_cast<std::size_t>(n), hal::StreamError::Ok};
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return {};
  if (errno == EIO || errno == ENXIO || errno == ENODEV) return {0, fail(hal::StreamError::Disconnected, "write", errno)};
  return {0, fail(hal::StreamError::IoError, "write", errno)};
}

void TermiosStream::discard_input() {
  if (fd_ < 0) return;
  if (::tcflush(fd_, TCIFLUSH) == 0) return;
  std::uint8_t sink[256];  // not a terminal we may flush: drain what is there
  for (int i = 0; i < 64 && ::read(fd_, sink, sizeof sink) > 0; ++i) {
  }
}

}  // namespace vf2::drivers::serial
