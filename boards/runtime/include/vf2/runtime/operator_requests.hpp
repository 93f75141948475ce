#pragma once
// The operator's requests (reset, teleop, path, pause, resume, stop) on their way from whoever asks — the
// viewer server's `POST /api/request/<name>` (the operator's page, `vf2ctl session`), on its own non-real-time
// thread — to the control task. A mailbox of one bit per request: post() from any thread, take() by the board's
// monitor, which hands each to ControlApp::request (itself an atomic, read by the tick). No lock, no allocation.
//
// A request only asks: the supervisor decides in the next tick. Teleop and PathFollow still need the
// operator's dead-man held (the Falcon's grip button and the safety node's enable switch) and everything
// healthy; a request the supervisor cannot grant in that tick is dropped, never kept for later.
#include <array>
#include <atomic>
#include <cstdint>
#include <string_view>

#include "vf2/runtime/control_app.hpp"

namespace vf2::runtime {

inline constexpr std::array<std::pair<std::string_view, Request>, 6> kRequestNames{{
    {"reset", Request::Reset},
    {"teleop", Request::Teleop},
    {"path", Request::Path},
    {"pause", Request::Pause},
    {"resume", Request::Resume},
    {"stop", Request::Stop},
}};

// "teleop" → Request::Teleop; false for any other text.
[[nodiscard]] inline bool parse_request(std::string_view name, Request& out) {
  for (const auto& [n, r] : kRequestNames)
    if (n == name) {
      out = r;
      return true;
    }
  return false;
}

class OperatorRequests {
 public:
  void post(Request r) noexcept {
    bits_.fetch_or(1u << static_cast<unsigned>(r), std::memory_order_relaxed);
    posted_.fetch_add(1, std::memory_order_relaxed);
  }
  // Every request posted since the last take (one bit each); 0 = none.
  [[nodiscard]] std::uint32_t take() noexcept { return bits_.exchange(0, std::memory_order_relaxed); }
  // Hands what was posted to the control task (the board's monitor, any non-real-time thread); returns the
  // bits handed over (0 = none).
  std::uint32_t forward_to(ControlApp& app) noexcept {
    const std::uint32_t bits = take();
    for (const auto& [n, r] : kRequestNames)
      if ((bits & (1u << static_cast<unsigned>(r))) != 0) app.request(r);
    return bits;
  }
  [[nodiscard]] std::uint64_t posted() const noexcept { return posted_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint32_t> bits_{0};
  std::atomic<std::uint64_t> posted_{0};
};

}  // namespace vf2::runtime
