#pragma once
// What the SocketCAN and socketpair backends share: one `struct can_frame` per datagram on a
// non-blocking file descriptor, waits bounded by ppoll(), errno turned into CanStatus and words.
#include <cstddef>

#include "vf2/hal/can_channel.hpp"

namespace vf2::drivers::estop_can {

struct ErrorText {
  char text[1024] = "no error";
  // "<call> failed: <strerror> (errno N)<hint>"
  void set_errno(const char* call, int err, const char* hint = "");
  void set(const char* message);
};

enum class FdRead : unsigned char { Frame, Nothing, Malformed, Closed, Failed };
// Waits until the fd is readable or `timeout` (ns, <= 0: no wait) passed; then reads one datagram.
FdRead read_can_frame(int fd, hal::Nanoseconds timeout, hal::CanFrame& out, int& err);
// Sends one frame without blocking and counts it (tx_frames or tx_failed); errno in `err` on failure.
bool write_can_frame(int fd, const hal::CanFrame& f, hal::CanChannelStats& stats, int& err);
// The errno of a send refused because the transmit queue is full (CanStatus::TxBufferFull): EAGAIN /
// EWOULDBLOCK on a full socket buffer, ENOBUFS on a full CAN controller queue.
bool tx_queue_full(int err);
// Monotonic time, for the remaining part of a receive timeout.
hal::Nanoseconds monotonic_now();

enum class FdReceive : unsigned char { Delivered, Timeout, Closed, Failed };
inline constexpr int kMaxDatagramsPerReceive = 1024;
// The receive loop of both fd backends: reads datagrams until `deliver(frame)` returns true for one
// (then copied to `out`), `timeout` (ns, <= 0: only what is already queued) has passed, or
// kMaxDatagramsPerReceive datagrams were read (bounded: a flood of dropped frames ends as Timeout,
// never a stuck loop). Malformed datagrams are counted in stats.rx_malformed and skipped; `deliver`
// counts what it takes or drops. Closed / Failed leave the errno (0 when there was none) in `err`.
template <typename Deliver>
FdReceive receive_can_frame(int fd, hal::Nanoseconds timeout, hal::CanChannelStats& stats, hal::CanFrame& out,
                            int& err, Deliver&& deliver) {
  const hal::Nanoseconds deadline = timeout > 0 ? monotonic_now() + timeout : 0;
  hal::Nanoseconds remaining = timeout;
  for (int budget = 0; budget < kMaxDatagramsPerReceive; ++budget) {
    hal::CanFrame f;
    err = 0;
    switch (read_can_frame(fd, remaining, f, err)) {
      case FdRead::Frame:
        if (deliver(f)) {
          out = f;
          return FdReceive::Delivered;
        }
        break;
      case FdRead::Malformed: ++stats.rx_malformed; break;
      case FdRead::Nothing: return FdReceive::Timeout;
      case FdRead::Closed: return FdReceive::Closed;
      case FdRead::Failed: return FdReceive::Failed;
    }
    if (timeout > 0) {
      remaining = deadline - monotonic_now();
      if (remaining <= 0) remaining = 0;
    }
  }
  return FdReceive::Timeout;
}

}  // namespace vf2::drivers::estop_can
