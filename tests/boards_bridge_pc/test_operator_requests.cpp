// The operator's request mailbox (boards/runtime/include/vf2/runtime/operator_requests.hpp): the names the viewer
// server's POST /api/request/<name> and `vf2ctl session` accept, and the bits the board's monitor takes. End to end
// (the HTTP endpoint, the daemon, the supervisor's answer): tests/boards_bridge_pc/check_first_motion.py.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "vf2/runtime/operator_requests.hpp"

using vf2::runtime::OperatorRequests;
using vf2::runtime::Request;

TEST_CASE("operator requests: every request has one name, and only those names parse", "[operator_requests]") {
  std::set<unsigned> seen;
  for (const auto& [name, r] : vf2::runtime::kRequestNames) {
    Request parsed{};
    REQUIRE(vf2::runtime::parse_request(name, parsed));
    CHECK(parsed == r);
    seen.insert(static_cast<unsigned>(r));
  }
  CHECK(seen.size() == 6);  // Reset, Teleop, Path, Pause, Resume, Stop: each once
  Request untouched = Request::Stop;
  for (const char* bad : {"", "Teleop", "teleop ", "jump", "reset/teleop"}) {
    CHECK_FALSE(vf2::runtime::parse_request(bad, untouched));
    CHECK(untouched == Request::Stop);
  }
}

TEST_CASE("operator requests: posted requests are taken once, each as its own bit", "[operator_requests]") {
  OperatorRequests box;
  CHECK(box.take() == 0u);
  box.post(Request::Reset);
  box.post(Request::Teleop);
  box.post(Request::Teleop);  // asked twice before the monitor looked: still one request
  CHECK(box.posted() == 3u);
  const std::uint32_t bits = box.take();
  CHECK(bits == ((1u << static_cast<unsigned>(Request::Reset)) | (1u << static_cast<unsigned>(Request::Teleop))));
  CHECK(box.take() == 0u);  // taken: nothing is kept for a later tick
  box.post(Request::Stop);
  CHECK(box.take() == (1u << static_cast<unsigned>(Request::Stop)));
}
