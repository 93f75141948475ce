#include "vf2/drivers/estop_can/socketcan_channel.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "vf2/drivers/estop_can/linux_can_frame.hpp"

namespace vf2::drivers::estop_can {

using hal::CanStatus;

const char* const kSocketCanSetupHint =
    " -- on the site PC: load SocketCAN (`sudo modprobe can && sudo modprobe can_raw`); for a virtual bus "
    "`sudo modprobe vcan && sudo ip link add dev vcan0 type vcan && sudo ip link set up vcan0`; for a real "
    "adapter `sudo ip link set can0 type can bitrate 500000 restart-ms 100 && sudo ip link set up can0`; "
    "check with `ip -details link show can0` and `candump -e can0`";

SocketCanChannel::SocketCanChannel(std::string interface_name) : interface_(std::move(interface_name)) {}

SocketCanChannel::~SocketCanChannel() { close(); }

bool SocketCanChannel::kernel_supports_can(std::string* why) {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (why != nullptr) {
      ErrorText t;
      t.set_errno("socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno, ": this kernel has no SocketCAN (AF_CAN) support");
      *why = t.text;
    }
    return false;
  }
  ::close(fd);
  return true;
}

CanStatus SocketCanChannel::open() {
  if (fd_ >= 0) return CanStatus::Ok;
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) {
    std::snprintf(error_.text, sizeof error_.text,
                  "CAN interface name \"%s\" is invalid: 1..%d characters expected", interface_.c_str(),
                  IFNAMSIZ - 1);
    return CanStatus::InvalidArgument;
  }
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT || err == ESOCKTNOSUPPORT) {
      char hint[2048];
      std::snprintf(hint, sizeof hint, ": this kernel has no SocketCAN (AF_CAN) support%s", kSocketCanSetupHint);
      error_.set_errno("socket(PF_CAN, SOCK_RAW, CAN_RAW)", err, hint);
      return CanStatus::Unsupported;
    }
    error_.set_errno("socket(PF_CAN, SOCK_RAW, CAN_RAW)", err);
    return CanStatus::SystemError;
  }
  const unsigned index = if_nametoindex(interface_.c_str());
  if (index == 0) {
    const int err = errno;
    char call[64];
    std::snprintf(call, sizeof call, "if_nametoindex(\"%s\")", interface_.c_str());
    char hint[2048];
    std::snprintf(hint, sizeof hint, ": no network interface named \"%s\"%s", interface_.c_str(),
                  kSocketCanSetupHint);
    error_.set_errno(call, err, hint);
    ::close(fd);
    return CanStatus::NoSuchInterface;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    char call[64];
    std::snprintf(call, sizeof call, "bind(CAN_RAW, \"%s\")", interface_.c_str());
    error_.set_errno(call, err, err == ENETDOWN ? ": the interface is down (`sudo ip link set up <if>`)" : "");
    ::close(fd);
    return CanStatus::SystemError;
  }
  fd_ = fd;
  bus_state_ = hal::CanBusState::ErrorActive;
  if (const CanStatus s = apply_filters(); s != CanStatus::Ok) {
    close();
    return s;
  }
  if (const CanStatus s = apply_error_mask(); s != CanStatus::Ok) {
    close();
    return s;
  }
  error_.set("no error");
  return CanStatus::Ok;
}

void SocketCanChannel::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

CanStatus SocketCanChannel::apply_filters() {
  if (fd_ < 0 || !filters_set_) return CanStatus::Ok;
  struct can_filter raw[hal::kCanMaxFilters];
  for (std::size_t i = 0; i < filter_count_; ++i) {
    const hal::CanFilter& f = filters_[i];
    // The format (EFF) bit always takes part in the match; RTR too unless remote frames are wanted.
    raw[i].can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
    raw[i].can_mask = f.mask | CAN_EFF_FLAG | (f.remote ? 0u : CAN_RTR_FLAG);
  }
  const socklen_t len = static_cast<socklen_t>(filter_count_ * sizeof(struct can_filter));
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filter_count_ ? raw : nullptr, len) != 0) {
    error_.set_errno("setsockopt(CAN_RAW_FILTER)", errno);
    return CanStatus::SystemError;
  }
  return CanStatus::Ok;
}

CanStatus SocketCanChannel::apply_error_mask() {
  if (fd_ < 0) return CanStatus::Ok;
  can_err_mask_t mask = error_mask_ & CAN_ERR_MASK;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) != 0) {
    error_.set_errno("setsockopt(CAN_RAW_ERR_FILTER)", errno);
    return CanStatus::SystemError;
  }
  return CanStatus::Ok;
}

CanStatus SocketCanChannel::set_filters(std::span<const hal::CanFilter> filters) {
  if (filters.size() > hal::kCanMaxFilters) {
    error_.set("set_filters: more than kCanMaxFilters (16) filters");
    return CanStatus::InvalidArgument;
  }
  for (std::size_t i = 0; i < filters.size(); ++i) filters_[i] = filters[i];
  filter_count_ = filters.size();
  filters_set_ = true;
  return apply_filters();
}

CanStatus SocketCanChannel::set_error_mask(std::uint32_t error_classes) {
  error_mask_ = error_classes;
  return apply_error_mask();
}

CanStatus SocketCanChannel::send(const hal::CanFrame& frame) {
  if (fd_ < 0) {
    error_.set("send on a closed SocketCAN channel");
    return CanStatus::NotOpen;
  }
  if (!hal::can_frame_valid(frame) || frame.error()) {
    ++stats_.tx_failed;
    error_.set("send: malformed frame or an error frame (only the CAN controller reports those)");
    return CanStatus::InvalidArgument;
  }
  int err = 0;
  if (write_can_frame(fd_, frame, stats_, err)) return CanStatus::Ok;
  error_.set_errno("send(CAN_RAW)", err);
  // ENETDOWN is an interface set down (or a controller stopped in bus-off without automatic restart).
  if (tx_queue_full(err)) return CanStatus::TxBufferFull;
  if (err == ENETDOWN) return bus_state_ == hal::CanBusState::BusOff ? CanStatus::BusOff : CanStatus::Disconnected;
  if (err == ENODEV || err == ENXIO) return CanStatus::Disconnected;
  return CanStatus::SystemError;
}

CanStatus SocketCanChannel::receive(hal::CanFrame& out, hal::Nanoseconds timeout) {
  if (fd_ < 0) {
    error_.set("receive on a closed SocketCAN channel");
    return CanStatus::NotOpen;
  }
  int err = 0;
  // The kernel has filtered already: every frame is delivered; error frames move the bus state.
  switch (receive_can_frame(fd_, timeout, stats_, out, err, [this](const hal::CanFrame& f) {
    if (f.error()) {
      bus_state_ = hal::next_bus_state(bus_state_, f);
      ++stats_.rx_error_frames;
    } else {
      ++stats_.rx_frames;
    }
    return true;
  })) {
    case FdReceive::Delivered: return CanStatus::Ok;
    case FdReceive::Timeout: return CanStatus::Timeout;
    case FdReceive::Closed:
      error_.set_errno("recv(CAN_RAW)", err, ": the CAN interface went down or away");
      return CanStatus::Disconnected;
    case FdReceive::Failed: break;
  }
  error_.set_errno("recv(CAN_RAW)", err);
  return CanStatus::SystemError;
}

}  // namespace vf2::drivers::estop_can
