#include "vf2/drivers/falcon/fd_ftdi_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace vf2::drivers::falcon {

using hal::FtdiIoResult;
using hal::LinkStatus;

namespace {
std::size_t control_payload_size(FdFtdiKind kind) {
  switch (kind) {
    case FdFtdiKind::Baud: return 4;
    case FdFtdiKind::Divisor: return 2;
    case FdFtdiKind::Line8N1:
    case FdFtdiKind::FlowNone: return 0;
    case FdFtdiKind::Dtr:
    case FdFtdiKind::Rts:
    case FdFtdiKind::Latency:
    case FdFtdiKind::Purge: return 1;
    case FdFtdiKind::Data: break;
  }
  return 0;
}

bool known_kind(std::uint8_t k) {
  switch (static_cast<FdFtdiKind>(k)) {
    case FdFtdiKind::Data:
    case FdFtdiKind::Baud:
    case FdFtdiKind::Divisor:
    case FdFtdiKind::Line8N1:
    case FdFtdiKind::FlowNone:
    case FdFtdiKind::Dtr:
    case FdFtdiKind::Rts:
    case FdFtdiKind::Latency:
    case FdFtdiKind::Purge: return true;
  }
  return false;
}

// The peer closed its end (or the socket is gone): POLLHUP / POLLRDHUP without waiting.
bool peer_hung_up(int fd) {
  pollfd p{fd, static_cast<short>(POLLRDHUP), 0};
  if (::poll(&p, 1, 0) < 0) return true;
  return (p.revents & (POLLHUP | POLLRDHUP | POLLNVAL | POLLERR)) != 0;
}
}  // namespace

bool decode_fd_ftdi(std::span<const std::uint8_t> datagram, FdFtdiMessage& out, const char*& why) {
  if (datagram.empty()) {
    why = "empty datagram";
    return false;
  }
  if (!known_kind(datagram[0])) {
    why = "unknown message kind";
    return false;
  }
  out = FdFtdiMessage{};
  out.kind = static_cast<FdFtdiKind>(datagram[0]);
  const auto payload = datagram.subspan(1);
  if (out.kind == FdFtdiKind::Data) {
    if (payload.empty() || payload.size() > kFdFtdiMaxData) {
      why = "data message with no bytes or more than 4096";
      return false;
    }
    out.data = payload;
    return true;
  }
  if (payload.size() != control_payload_size(out.kind)) {
    why = "control message of the wrong size";
    return false;
  }
  for (std::size_t i = 0; i < payload.size(); ++i) out.value |= static_cast<std::uint32_t>(payload[i]) << (8 * i);
  return true;
}

std::size_t encode_fd_ftdi_control(FdFtdiKind kind, std::uint32_t value, std::span<std::uint8_t, 8> out) {
  out[0] = static_cast<std::uint8_t>(kind);
  const std::size_t n = control_payload_size(kind);
  for (std::size_t i = 0; i < n; ++i) out[1 + i] = static_cast<std::uint8_t>(value >> (8 * i));
  return 1 + n;
}

void replay_fd_ftdi(const FdFtdiMessage& m, hal::FtdiLink& chip) {
  switch (m.kind) {
    case FdFtdiKind::Data: (void)chip.write(m.data); break;
    case FdFtdiKind::Baud: (void)chip.set_baud_rate(m.value); break;
    case FdFtdiKind::Divisor: (void)chip.set_baud_divisor(static_cast<std::uint16_t>(m.value)); break;
    case FdFtdiKind::Line8N1: (void)chip.set_line_8n1(); break;
    case FdFtdiKind::FlowNone: (void)chip.set_flow_control_none(); break;
    case FdFtdiKind::Dtr: (void)chip.set_dtr(m.value != 0); break;
    case FdFtdiKind::Rts: (void)chip.set_rts(m.value != 0); break;
    case FdFtdiKind::Latency: (void)chip.set_latency_timer(static_cast<std::uint8_t>(m.value)); break;
    case FdFtdiKind::Purge: (void)chip.purge(static_cast<hal::FtdiPurge>(m.value)); break;
  }
}

bool check_inherited_seqpacket(int fd, std::string& why) {
  if (fd < 0 || ::fcntl(fd, F_GETFD) < 0) {
    why = "descriptor " + std::to_string(fd) + " is not open (start vf2d under the process that provides it, e.g. "
          "`vf2hil mock-falcon --fd " + std::to_string(fd) + " vf2d …` or `vf2hil mock-safety-node --fd " + std::to_string(fd) +
          " vf2d …`)";
    return false;
  }
  int type = 0, domain = 0;
  socklen_t len = sizeof type;
  socklen_t dlen = sizeof domain;
  if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || ::getsockopt(fd, SOL_SOCKET, SO_DOMAIN, &domain, &dlen) != 0 ||
      type != SOCK_SEQPACKET || domain != AF_UNIX) {
    why = "descriptor " + std::to_string(fd) + " is not an AF_UNIX SOCK_SEQPACKET socket";
    return false;
  }
  if (peer_hung_up(fd)) {
    why = "the process on the other end of descriptor " + std::to_string(fd) + " has closed it";
    return false;
  }
  return true;
}

FdFtdiLink::FdFtdiLink(int fd) : fd_(fd) {
  set_error("");
  if (fd_ >= 0) {
    const int fl = ::fcntl(fd_, F_GETFL);
    if (fl >= 0) (void)::fcntl(fd_, F_SETFL, fl | O_NONBLOCK);
    (void)::fcntl(fd_, F_SETFD, FD_CLOEXEC);  // not passed on to what the daemon might start
  }
}

FdFtdiLink::~FdFtdiLink() {
  if (fd_ >= 0) ::close(fd_);
}

void FdFtdiLink::set_error(const char* text) { std::snprintf(error_.data(), error_.size(), "%s", text); }

LinkStatus FdFtdiLink::fail_errno(const char* call, int err) {
  std::snprintf(error_.data(), error_.size(), "%s on fd:%d failed: %s (errno %d)", call, fd_, std::strerror(err), err);
  if (err == EPIPE || err == ECONNRESET || err == ENOTCONN) {
    peer_gone_ = true;
    return LinkStatus::Disconnected;
  }
  return LinkStatus::IoError;
}

LinkStatus FdFtdiLink::open() {
  std::string why;
  if (!check_inherited_seqpacket(fd_, why)) {
    set_error(why.c_str());
    return fd_ >= 0 && ::fcntl(fd_, F_GETFD) >= 0 ? LinkStatus::Disconnected : LinkStatus::NotFound;
  }
  peer_gone_ = false;
  open_ = true;
  set_error("");
  return LinkStatus::Ok;
}

LinkStatus FdFtdiLink::usable() {
  if (!open_) {
    set_error("link not open");
    return LinkStatus::NotOpen;
  }
  if (peer_gone_) {
    std::snprintf(error_.data(), error_.size(), "the mock Falcon on fd:%d closed its end", fd_);
    return LinkStatus::Disconnected;
  }
  return LinkStatus::Ok;
}

FtdiIoResult FdFtdiLink::read(std::span<std::uint8_t> out) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return {s, 0};
  std::size_t n = 0;
  // Bounded: at most out.size() datagrams (each gives at least one byte) or until the queue is empty.
  for (std::size_t guard = 0; n < out.size() && guard <= out.size(); ++guard) {
    if (rx_begin_ == rx_end_) {
      const ssize_t got = ::recv(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT);
      if (got == 0) {
        peer_gone_ = true;
        std::snprintf(error_.data(), error_.size(), "the mock Falcon on fd:%d closed its end", fd_);
        return {n > 0 ? LinkStatus::Ok : LinkStatus::Disconnected, n};
      }
      if (got < 0) {
        const int err = errno;
        if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) break;
        return {fail_errno("recv", err), n};
      }
      FdFtdiMessage m;
      const char* why = "";
      if (!decode_fd_ftdi(std::span<const std::uint8_t>(rx_.data(), static_cast<std::size_t>(got)), m, why) ||
          m.kind != FdFtdiKind::Data) {
        continue;  // not bytes from the device: nothing for the host (the framer never sees it)
      }
      rx_begin_ = 1;
      rx_end_ = static_cast<std::size_t>(got);
    }
    while (n < out.size() && rx_begin_ < rx_end_) out[n++] = rx_[rx_begin_++];
    if (rx_begin_ == rx_end_) rx_begin_ = rx_end_ = 0;
  }
  return {LinkStatus::Ok, n};
}

FtdiIoResult FdFtdiLink::write(std::span<const std::uint8_t> data) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return {s, 0};
  std::size_t sent = 0;
  while (sent < data.size()) {
    const std::size_t chunk = std::min(data.size() - sent, kFdFtdiMaxData);
    tx_[0] = static_cast<std::uint8_t>(FdFtdiKind::Data);
    std::memcpy(tx_.data() + 1, data.data() + sent, chunk);
    const ssize_t w = ::send(fd_, tx_.data(), chunk + 1, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (w < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK) break;  // the buffer is full: fewer accepted, as a full FIFO
      return {fail_errno("send", err), sent};
    }
    sent += chunk;
  }
  return {LinkStatus::Ok, sent};
}

LinkStatus FdFtdiLink::control(FdFtdiKind kind, std::uint32_t value) {
  if (const LinkStatus s = usable(); s != LinkStatus::Ok) return s;
  std::array<std::uint8_t, 8> msg{};
  const std::size_t n = encode_fd_ftdi_control(kind, value, msg);
  if (::send(fd_, msg.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL) < 0) return fail_errno("send (FTDI control)", errno);
  return LinkStatus::Ok;
}

LinkStatus FdFtdiLink::set_baud_rate(std::uint32_t baud) {
  if (baud == 0) {
    set_error("baud rate 0");
    return LinkStatus::InvalidArgument;
  }
  return control(FdFtdiKind::Baud, baud);
}
LinkStatus FdFtdiLink::set_baud_divisor(std::uint16_t divisor) { return control(FdFtdiKind::Divisor, divisor); }
LinkStatus FdFtdiLink::set_line_8n1() { return control(FdFtdiKind::Line8N1, 0); }
LinkStatus FdFtdiLink::set_flow_control_none() { return control(FdFtdiKind::FlowNone, 0); }
LinkStatus FdFtdiLink::set_dtr(bool high) { return control(FdFtdiKind::Dtr, high ? 1U : 0U); }
LinkStatus FdFtdiLink::set_rts(bool high) { return control(FdFtdiKind::Rts, high ? 1U : 0U); }
LinkStatus FdFtdiLink::set_latency_timer(std::uint8_t ms) { return control(FdFtdiKind::Latency, ms); }

LinkStatus FdFtdiLink::purge(hal::FtdiPurge which) {
  if (const LinkStatus s = control(FdFtdiKind::Purge, static_cast<std::uint32_t>(which)); s != LinkStatus::Ok) return s;
  // The receive purge also drops what is already on its way in this socket (the chip's RX FIFO and
  // the bytes in flight are both gone after a purge on the real chip). Bounded by the queue length.
  if (which == hal::FtdiPurge::Receive || which == hal::FtdiPurge::Both) {
    rx_begin_ = rx_end_ = 0;
    for (int i = 0; i < 4096; ++i) {
      const ssize_t got = ::recv(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT);
      if (got <= 0) {
        if (got == 0) peer_gone_ = true;
        break;
      }
    }
    rx_begin_ = rx_end_ = 0;
  }
  return LinkStatus::Ok;
}

}  // namespace vf2::drivers::falcon
