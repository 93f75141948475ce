#pragma once
// CAN channel: classic CAN 2.0 frames (up to 8 data bytes) sent and received without blocking
// longer than a caller-given timeout, with receive filters, error frames and the bus state.
//
// The frame is a plain struct, free of Linux headers, so the interface and everything above it
// (the CANopen codec, the safety-I/O node, the mocks) build anywhere. The backends convert:
//   drivers/estop_can: SocketCAN (PF_CAN/SOCK_RAW/CAN_RAW) and a socketpair carrying the same
//                      `struct can_frame` bytes (tests, HIL);
//   hal/mocks:         an in-memory lockstep bus (deterministic simulation).
// The values of the error-class bits below are those of linux/can/error.h, so an error frame
// means the same thing whichever backend carried it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "vf2/hal/clock.hpp"

namespace vf2::hal {

inline constexpr std::uint32_t kCanStandardIdMask = 0x7FFu;       // 11-bit identifier
inline constexpr std::uint32_t kCanExtendedIdMask = 0x1FFFFFFFu;  // 29-bit identifier
inline constexpr std::uint8_t kCanMaxDlc = 8;

// CanFrame::flags
inline constexpr std::uint8_t kCanFlagExtended = 0x01;  // 29-bit identifier (CAN_EFF_FLAG)
inline constexpr std::uint8_t kCanFlagRemote = 0x02;    // remote transmission request (CAN_RTR_FLAG)
inline constexpr std::uint8_t kCanFlagError = 0x04;     // error frame from the controller (CAN_ERR_FLAG)

struct CanFrame {
  // Identifier without flags. For an error frame: the error-class bits (kCanErr*).
  std::uint32_t id = 0;
  std::uint8_t flags = 0;
  std::uint8_t dlc = 0;  // number of valid bytes in data, 0..8
  std::array<std::uint8_t, kCanMaxDlc> data{};

  [[nodiscard]] bool extended() const { return (flags & kCanFlagExtended) != 0; }
  [[nodiscard]] bool remote() const { return (flags & kCanFlagRemote) != 0; }
  [[nodiscard]] bool error() const { return (flags & kCanFlagError) != 0; }
  friend bool operator==(const CanFrame&, const CanFrame&) = default;
};

// Error classes of an error frame (CanFrame::id when kCanFlagError is set), linux/can/error.h.
inline constexpr std::uint32_t kCanErrTxTimeout = 0x001;
inline constexpr std::uint32_t kCanErrLostArbitration = 0x002;
inline constexpr std::uint32_t kCanErrController = 0x004;  // details in data[1]
inline constexpr std::uint32_t kCanErrProtocol = 0x008;    // details in data[2], data[3]
inline constexpr std::uint32_t kCanErrTransceiver = 0x010;
inline constexpr std::uint32_t kCanErrNoAck = 0x020;
inline constexpr std::uint32_t kCanErrBusOff = 0x040;
inline constexpr std::uint32_t kCanErrBusError = 0x080;
inline constexpr std::uint32_t kCanErrRestarted = 0x100;   // the controller left bus-off
inline constexpr std::uint32_t kCanErrAllClasses = 0x1FFFFFFFu;
inline constexpr std::uint8_t kCanErrorFrameDlc = 8;
// data[1] of a kCanErrController frame
inline constexpr std::uint8_t kCanCtrlRxOverflow = 0x01;
inline constexpr std::uint8_t kCanCtrlTxOverflow = 0x02;
inline constexpr std::uint8_t kCanCtrlRxWarning = 0x04;
inline constexpr std::uint8_t kCanCtrlTxWarning = 0x08;
inline constexpr std::uint8_t kCanCtrlRxPassive = 0x10;
inline constexpr std::uint8_t kCanCtrlTxPassive = 0x20;
inline constexpr std::uint8_t kCanCtrlActive = 0x40;  // back to error-active

// A receive filter, SocketCAN semantics: a frame passes when it has the same frame format
// (standard/extended) and (frame.id & mask) == (id & mask). Remote frames pass only when
// `remote` is set (CANopen never uses them on our COB-IDs).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
  bool remote = false;
};
inline constexpr std::size_t kCanMaxFilters = 16;

enum class CanBusState : std::uint8_t {
  ErrorActive,   // normal
  ErrorWarning,  // error counters above 96
  ErrorPassive,  // error counters above 127: may still talk, but something is wrong
  BusOff,        // transmit error counter above 255: the controller is off the bus
};

enum class CanStatus : std::uint8_t {
  Ok = 0,
  Timeout,          // receive: no frame within the timeout (not an error)
  NotOpen,          // open() was not called or failed
  InvalidArgument,  // malformed frame (dlc > 8, id out of range), too many filters, bad name
  Unsupported,      // the kernel has no SocketCAN (AF_CAN) support
  NoSuchInterface,  // no network interface of that name
  BusOff,           // the controller is bus-off: nothing can be sent
  TxBufferFull,     // the transmit queue is full: frame not sent
  Disconnected,     // the peer or the interface went away
  SystemError,      // any other OS error; last_error() has the call and errno text
};
[[nodiscard]] constexpr const char* to_string(CanStatus s) {
  switch (s) {
    case CanStatus::Ok: return "ok";
    case CanStatus::Timeout: return "timeout";
    case CanStatus::NotOpen: return "not open";
    case CanStatus::InvalidArgument: return "invalid argument";
    case CanStatus::Unsupported: return "SocketCAN not supported by this kernel";
    case CanStatus::NoSuchInterface: return "no such CAN interface";
    case CanStatus::BusOff: return "bus-off";
    case CanStatus::TxBufferFull: return "transmit buffer full";
    case CanStatus::Disconnected: return "disconnected";
    case CanStatus::SystemError: return "system error";
  }
  return "unknown";
}
[[nodiscard]] constexpr const char* to_string(CanBusState s) {
  switch (s) {
    case CanBusState::ErrorActive: return "error-active";
    case CanBusState::ErrorWarning: return "error-warning";
    case CanBusState::ErrorPassive: return "error-passive";
    case CanBusState::BusOff: return "bus-off";
  }
  return "unknown";
}

struct CanChannelStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;          // delivered data frames
  std::uint64_t rx_error_frames = 0;    // delivered error frames
  std::uint64_t rx_filtered = 0;        // dropped by the software filter (emulating backends only)
  std::uint64_t rx_lost_bus_off = 0;    // data frames that arrived while bus-off (emulating backends)
  std::uint64_t rx_malformed = 0;       // bytes that were not a valid frame
  std::uint64_t tx_failed = 0;
};

class CanChannel {
 public:
  virtual ~CanChannel() = default;

  virtual CanStatus open() = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;

  // Queues one frame; never blocks. Error frames can be sent only by test backends (they stand
  // for the controller's own error reports); SocketCAN refuses them.
  virtual CanStatus send(const CanFrame& frame) = 0;
  // Waits at most `timeout` for one frame (0 = just look). Error frames arrive as frames with
  // kCanFlagError when their class is in the error mask. Lockstep backends never wait.
  virtual CanStatus receive(CanFrame& out, Nanoseconds timeout) = 0;

  // Replaces the receive filters; a frame passes when any filter matches. An empty list
  // receives no data frames (the default, before any call, receives all).
  virtual CanStatus set_filters(std::span<const CanFilter> filters) = 0;
  // Which error classes are delivered as error frames (0 = none, the default).
  virtual CanStatus set_error_mask(std::uint32_t error_classes) = 0;

  [[nodiscard]] virtual CanBusState bus_state() const = 0;
  [[nodiscard]] virtual const CanChannelStats& stats() const = 0;
  // What went wrong last, in words (which call, errno text, what to do). Never null.
  [[nodiscard]] virtual const char* last_error() const = 0;
};

// --- shared helpers (hal/src/can_frame.cpp) ---

// A frame every backend may carry: dlc <= 8, id within 11/29 bits, unused data bytes zero is NOT
// required (receivers look at dlc bytes only). Error frames: dlc == 8.
[[nodiscard]] bool can_frame_valid(const CanFrame& f);
[[nodiscard]] bool can_filter_matches(const CanFilter& filter, const CanFrame& f);
// The bus state after the controller reported `error_frame` (a frame with kCanFlagError).
[[nodiscard]] CanBusState next_bus_state(CanBusState current, const CanFrame& error_frame);
// An error frame of the given classes (and controller-status byte), as a controller reports it.
[[nodiscard]] CanFrame make_error_frame(std::uint32_t error_classes, std::uint8_t controller_status = 0);
// Words for an error frame's classes, e.g. "bus-off, controller problem (rx passive)". Writes at most
// `size` bytes (always terminated); returns buf.
const char* describe_error_frame(const CanFrame& f, char* buf, std::size_t size);

// Receive-side behaviour of a kernel CAN socket, for the backends that have no kernel CAN stack
// (socketpair, in-memory): filters, the error mask, and the bus state driven by error frames
// (bus-off: data frames are lost and nothing can be sent until the controller reports a restart).
class CanSoftwareFilter {
 public:
  CanSoftwareFilter();
  CanStatus set_filters(std::span<const CanFilter> filters);
  void set_error_mask(std::uint32_t classes) { error_mask_ = classes; }
  enum class Verdict : std::uint8_t { Deliver, Drop };
  // Updates the bus state from error frames and counts into `stats`.
  Verdict admit(const CanFrame& f, CanChannelStats& stats);
  [[nodiscard]] CanBusState bus_state() const { return bus_state_; }
  void reset_bus_state() { bus_state_ = CanBusState::ErrorActive; }

 private:
  std::array<CanFilter, kCanMaxFilters> filters_{};
  std::size_t filter_count_ = 0;
  std::uint32_t error_mask_ = 0;
  CanBusState bus_state_ = CanBusState::ErrorActive;
};

}  // namespace vf2::hal
