// The in-memory lockstep bus and the mock node's script and fault machinery on their own.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "vf2/hal/safety_io.hpp"
#include "vf2/mocks/memory_can_bus.hpp"
#include "vf2/mocks/mock_safety_node.hpp"

using namespace vf2;
using hal::CanFrame;
using hal::CanStatus;
namespace co = vf2::hal::canopen;
constexpr hal::Nanoseconds kMs = hal::kNsPerMs;

TEST_CASE("MemoryCanBus broadcasts to every other open endpoint, in order", "[mock][can]") {
  mocks::MemoryCanBus bus;
  auto& a = bus.endpoint(0);
  auto& b = bus.endpoint(1);
  auto& c = bus.endpoint(2);
  auto& closed = bus.endpoint(3);
  REQUIRE(a.open() == CanStatus::Ok);
  REQUIRE(b.open() == CanStatus::Ok);
  REQUIRE(c.open() == CanStatus::Ok);
  CanFrame f1, f2;
  f1.id = 0x101;
  f2.id = 0x102;
  REQUIRE(a.send(f1) == CanStatus::Ok);
  REQUIRE(a.send(f2) == CanStatus::Ok);
  CanFrame got;
  for (auto* ep : {&b, &c}) {
    REQUIRE(ep->receive(got, 0) == CanStatus::Ok);
    CHECK(got.id == 0x101u);
    REQUIRE(ep->receive(got, 0) == CanStatus::Ok);
    CHECK(got.id == 0x102u);
    CHECK(ep->receive(got, 0) == CanStatus::Timeout);
  }
  CHECK(a.receive(got, 0) == CanStatus::Timeout);  // no echo of one's own frames
  CHECK(closed.receive(got, 0) == CanStatus::NotOpen);
  CHECK(closed.send(f1) == CanStatus::NotOpen);
  CHECK(a.stats().tx_frames == 2);
  CHECK(b.stats().rx_frames == 2);
}

TEST_CASE("MemoryCanBus: a full receive queue loses the newest frames and counts them", "[mock][can]") {
  mocks::MemoryCanBus bus;
  auto& a = bus.endpoint(0);
  auto& b = bus.endpoint(1);
  REQUIRE(a.open() == CanStatus::Ok);
  REQUIRE(b.open() == CanStatus::Ok);
  CanFrame f;
  for (std::uint32_t i = 0; i < mocks::MemoryCanBus::kQueueCapacity + 10; ++i) {
    f.id = i & 0x7FF;
    REQUIRE(a.send(f) == CanStatus::Ok);
  }
  CHECK(b.pending() == mocks::MemoryCanBus::kQueueCapacity);
  CHECK(b.rx_overflows() == 10);
  CanFrame got;
  REQUIRE(b.receive(got, 0) == CanStatus::Ok);
  CHECK(got.id == 0u);  // the oldest is kept
  CanFrame bad;
  bad.dlc = 9;
  CHECK(a.send(bad) == CanStatus::InvalidArgument);
}

TEST_CASE("MockSafetyNode: script steps run at their time, in time order", "[mock][script]") {
  mocks::MemoryCanBus bus;
  auto& ctl = bus.endpoint(0);
  REQUIRE(ctl.open() == CanStatus::Ok);
  REQUIRE(bus.endpoint(1).open() == CanStatus::Ok);
  mocks::MockSafetyNode node(bus.endpoint(1), {});
  std::vector<mocks::ScriptStep> script(3);
  script[0].at = 30 * kMs;
  script[0].action = mocks::ScriptAction::ReleaseEstop;
  script[1].at = 10 * kMs;
  script[1].action = mocks::ScriptAction::PressEstop;
  script[2].at = 20 * kMs;
  script[2].action = mocks::ScriptAction::EnableSwitchOn;
  REQUIRE(node.load_script(script));
  node.power_on(0);
  node.step(9 * kMs);
  CHECK(node.inputs() == co::DigitalInputs{true, false});
  node.step(10 * kMs);
  CHECK(node.inputs() == co::DigitalInputs{false, false});
  node.step(25 * kMs);
  CHECK(node.inputs() == co::DigitalInputs{false, true});
  node.step(30 * kMs);
  CHECK(node.inputs() == co::DigitalInputs{true, true});
  std::vector<mocks::ScriptStep> too_long(mocks::MockSafetyNode::kMaxScriptSteps + 1);
  CHECK_FALSE(node.load_script(too_long));
}

TEST_CASE("MockSafetyNode: heartbeat every period in pre-operational, TPDO1 on change and on the event timer",
          "[mock][heartbeat][pdo]") {
  mocks::MemoryCanBus bus;
  auto& ctl = bus.endpoint(0);
  REQUIRE(ctl.open() == CanStatus::Ok);
  REQUIRE(bus.endpoint(1).open() == CanStatus::Ok);
  mocks::MockSafetyNode node(bus.endpoint(1), {});
  node.power_on(0);
  for (hal::Nanoseconds t = 0; t <= 100 * kMs; t += kMs) node.step(t);
  // Boot-up at 0, then heartbeats (7F) at 10, 20, ..., 100 ms; no PDO while pre-operational.
  std::vector<CanFrame> rx;
  CanFrame f;
  while (ctl.receive(f, 0) == CanStatus::Ok) rx.push_back(f);
  REQUIRE(rx.size() == 11);
  CHECK(rx[0].id == 0x710u);
  CHECK(rx[0].data[0] == 0x00);
  for (std::size_t i = 1; i < rx.size(); ++i) {
    CHECK(rx[i].id == 0x710u);
    CHECK(rx[i].data[0] == 0x7F);
  }
  // Start: TPDO1 at once, then every 10 ms; a change sends at once and restarts the timer.
  CanFrame start;
  REQUIRE(co::encode_nmt(co::NmtCommand::Start, 16, start) == co::Error::Ok);
  REQUIRE(ctl.send(start) == CanStatus::Ok);
  std::vector<hal::Nanoseconds> tpdo_times;
  for (hal::Nanoseconds t = 101 * kMs; t <= 140 * kMs; t += kMs) {
    if (t == 115 * kMs) node.press_estop();
    node.step(t);
    while (ctl.receive(f, 0) == CanStatus::Ok)
      if (f.id == 0x190u) tpdo_times.push_back(t);
  }
  const std::vector<hal::Nanoseconds> expected = {101 * kMs, 111 * kMs, 115 * kMs, 125 * kMs, 135 * kMs};
  CHECK(tpdo_times == expected);
}

TEST_CASE("describe_causes names every cause", "[safety-io]") {
  char buf[512];
  CHECK(std::string(hal::describe_causes(0, buf, sizeof buf)) == "none");
  CHECK(std::string(hal::describe_causes(hal::kCauseEstopPressed | hal::kCauseInputsStale, buf, sizeof buf)) ==
        "e-stop pressed or chain open, inputs stale");
  const std::string all = hal::describe_causes(0x7FF, buf, sizeof buf);
  for (const char* word : {"not active", "no node heartbeat", "node not operational", "no inputs", "bus-off",
                           "error frame", "malformed", "EMCY", "channel fault"})
    CHECK(all.find(word) != std::string::npos);
  char tiny[10];
  hal::describe_causes(0x7FF, tiny, sizeof tiny);
  CHECK(std::strlen(tiny) < sizeof tiny);
}
