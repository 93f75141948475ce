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
// Sends one frame without blocking; errno in `err` on failure.
bool write_can_frame(int fd, const hal::CanFrame& f, int& err);
// Monotonic time, for the remaining part of a receive timeout.
hal::Nanoseconds monotonic_now();

}  // namespace vf2::drivers::estop_can
