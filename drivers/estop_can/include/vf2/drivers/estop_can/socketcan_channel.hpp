#pragma once
// The real CAN channel: a Linux SocketCAN raw socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one
// interface by name (can0, vcan0, ...). Receive filters go to CAN_RAW_FILTER, the error mask to
// CAN_RAW_ERR_FILTER; the bus state follows the error frames the kernel delivers (bus-off,
// restarted, error-passive/warning). Where the kernel has no CAN support, open() returns
// CanStatus::Unsupported and last_error() says which call failed, the errno text, and how to get
// vcan or a real adapter up on the site PC.
#include <string>

#include "vf2/drivers/estop_can/fd_can_io.hpp"
#include "vf2/hal/can_channel.hpp"

namespace vf2::drivers::estop_can {

class SocketCanChannel final : public hal::CanChannel {
 public:
  explicit SocketCanChannel(std::string interface_name);
  ~SocketCanChannel() override;
  SocketCanChannel(const SocketCanChannel&) = delete;
  SocketCanChannel& operator=(const SocketCanChannel&) = delete;

  hal::CanStatus open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return fd_ >= 0; }
  hal::CanStatus send(const hal::CanFrame& frame) override;  // refuses error frames
  hal::CanStatus receive(hal::CanFrame& out, hal::Nanoseconds timeout) override;
  hal::CanStatus set_filters(std::span<const hal::CanFilter> filters) override;
  hal::CanStatus set_error_mask(std::uint32_t error_classes) override;
  [[nodiscard]] hal::CanBusState bus_state() const override { return bus_state_; }
  [[nodiscard]] const hal::CanChannelStats& stats() const override { return stats_; }
  [[nodiscard]] const char* last_error() const override { return error_.text; }
  [[nodiscard]] const std::string& interface_name() const { return interface_; }

  // Whether this kernel can create a CAN_RAW socket at all; `why` gets the failure text.
  static bool kernel_supports_can(std::string* why = nullptr);

 private:
  hal::CanStatus apply_filters();
  hal::CanStatus apply_error_mask();

  std::string interface_;
  int fd_ = -1;
  std::array<hal::CanFilter, hal::kCanMaxFilters> filters_{};
  std::size_t filter_count_ = 0;
  bool filters_set_ = false;  // false: kernel default (receive everything)
  std::uint32_t error_mask_ = 0;
  hal::CanBusState bus_state_ = hal::CanBusState::ErrorActive;
  hal::CanChannelStats stats_;
  ErrorText error_;
};

// The how-to appended to "no SocketCAN" and "no such interface" messages.
extern const char* const kSocketCanSetupHint;

}  // namespace vf2::drivers::estop_can
