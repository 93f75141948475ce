#pragma once
// "fd:N" in a device setting ([safety_io] interface, [falcon] device): the device is the already open
// file descriptor N the daemon inherited from the process that started it — a host-side mock in
// another process (`vf2hil mock-safety-node --fd N …`, `vf2hil mock-falcon --fd N …`) on the other
// end of a socketpair — instead of SocketCAN or libftdi1. The drivers speak the same frames over it.
// Header-only (the fuzz build compiles the configuration reader from its own object list).
#include <string_view>

namespace vf2::config {

// The smallest and largest descriptor accepted: 0..2 are stdin/stdout/stderr, and a daemon started
// by a launcher never inherits more than a few hundred.
inline constexpr int kMinInheritedFd = 3;
inline constexpr int kMaxInheritedFd = 1023;

// N for "fd:N" with N a decimal number in [kMinInheritedFd, kMaxInheritedFd]; -1 for anything else
// (not "fd:", no digits, other characters, out of range).
[[nodiscard]] constexpr int inherited_fd(std::string_view spec) {
  if (spec.size() < 4 || spec.size() > 7 || spec.substr(0, 3) != "fd:") return -1;
  int n = 0;
  for (const char c : spec.substr(3)) {
    if (c < '0' || c > '9') return -1;
    n = n * 10 + (c - '0');
  }
  return n >= kMinInheritedFd && n <= kMaxInheritedFd ? n : -1;
}
// True when the text starts like a descriptor spec (so a bad N gets the descriptor message, not the
// interface-name one).
[[nodiscard]] constexpr bool looks_like_fd_spec(std::string_view spec) { return spec.substr(0, 3) == "fd:"; }

}  // namespace vf2::config
