// The overrun-burst stop on the real-time runner (boards/README.md: "an overrun of cycle k is seen at
// tick k + 1: the stop begins within 2 ticks"). The sim board's devices (the real drivers on the mocks)
// and the ControlApp, composed as on the bridge PC — the ControlApp's begin_cycle fed by the SCHED_FIFO
// RealtimeRunner itself before every tick, nothing sampled by another thread — brought to Teleop in real
// time; then a task seam sleeps 1.5 periods in budget + 1 consecutive ticks. The stop must begin no later
// than 2 ticks after the tick whose overrun completed the burst; the negative control (a quarter of the
// budget) does not stop.
//
// The budget is 200 here, not the default 10: on the shared build machine the FIFO thread's wake-up
// latency alone overruns a few ticks per second now and then (see test_device_keeper.cpp), which would
// make "the budget does not stop" a coin toss at 10. An extra overrun from the machine can only make the
// stop come earlier, which the bound allows.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "vf2/boards/sim_board.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/runtime/control_app.hpp"

using namespace vf2;

namespace {

constexpr std::uint32_t kBudget = 200;

runtime::AppParams params() {
  runtime::AppParams p = hil::default_app_params();
  p.overrun_budget = kBudget;
  return p;
}

// The runner's task: the mocks step on the real-time thread, then the ControlApp ticks (the sim board's
// order); begin_cycle goes to the ControlApp untouched.
struct RtSite final : rtos::Task {
  RtSite() : board(boards::default_sim_params(boards::sim_firmware_dir(), 1)), app(params(), board.haptic(), board.robot(), board.safety(), maps) {
    field::MapConfig mc;
    const auto cloud = scene::default_bridge_cloud(5'000, 3);
    mc.max_points = cloud.size() + 16;
    auto map = std::make_unique<field::OccupancyMap>(mc);
    REQUIRE(map->load(cloud).status == Status::Ok);
    std::unique_ptr<field::OccupancyMap> first = std::move(map);
    (void)maps.publish(first);
  }
  void begin_cycle(const rtos::CycleCounters& before) noexcept override { app.begin_cycle(before); }
  void tick(hal::Nanoseconds now) override {
    if (t0 < 0) {
      t0 = now;
      board.power_on(0);
    }
    const hal::Nanoseconds t = now - t0;
    mocks::MockFalcon& f = board.falcon_mock();
    if (t < 600 * hal::kNsPerMs) f.set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * static_cast<double>(t) / 600e6)));
    f.set_buttons(0x1);  // the dead-man held
    board.step_devices(t);
    app.tick(t);
    const std::uint64_t k = ++ticks;
    if (stop_tick.load() == 0 && app.state() == SafetyState::Stopping) {
      stop_reason.store(static_cast<std::uint8_t>(app.gates().reason));
      stop_tick.store(k);
    }
    // The seam: this tick takes 1.5 periods (the runner counts its overrun, the task sees it next tick).
    if (slow_left.load() > 0) {
      slow_left.fetch_sub(1);
      std::this_thread::sleep_for(std::chrono::microseconds(1500));
      last_slow_tick.store(k);
    }
  }
  boards::SimBoard board;
  field::MapExchange maps;
  runtime::ControlApp app;
  hal::Nanoseconds t0 = -1;
  std::uint64_t ticks = 0;
  std::atomic<int> slow_left{0};
  std::atomic<std::uint64_t> last_slow_tick{0}, stop_tick{0};
  std::atomic<std::uint8_t> stop_reason{0};
};

bool wait_state(const RtSite& s, SafetyState want, int ms) {
  for (int i = 0; i < ms; ++i) {
    if (s.app.state() == want) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return s.app.state() == want;
}

void to_teleop(RtSite& s, rtos::RealtimeRunner& runner) {
  (void)runner.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  s.app.request(runtime::Request::Reset);
  REQUIRE(wait_state(s, SafetyState::Ready, 1500));
  s.app.request(runtime::Request::Teleop);
  REQUIRE(wait_state(s, SafetyState::Teleop, 200));
}

}  // namespace

TEST_CASE("Real-time runner: budget + 1 forced overruns stop the ControlApp within 2 ticks, a quarter of the budget does not",
          "[site][overrun][realtime]") {
  rtos::RealtimeRunnerConfig rc;
  rc.warn_if_degraded = false;
  SECTION("budget + 1 overruns: Stopping (OverrunBudget) at most 2 ticks after the last") {
    RtSite s;
    rtos::RealtimeRunner runner(s, rc);
    to_teleop(s, runner);
    const std::uint64_t before = runner.stats().counters.overruns;
    s.slow_left.store(static_cast<int>(kBudget) + 1);
    for (int i = 0; i < 3000 && s.stop_tick.load() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    s.slow_left.store(0);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    runner.stop();
    const std::uint64_t stop = s.stop_tick.load();
    const std::uint64_t last = s.last_slow_tick.load();
    INFO("overruns before the burst " << before << ", after " << runner.stats().counters.overruns << "; last slow tick "
                                      << last << ", Stopping at tick " << stop);
    REQUIRE(stop != 0);
    CHECK(static_cast<SafetyReason>(s.stop_reason.load()) == SafetyReason::OverrunBudget);
    CHECK(stop <= last + 2);
  }
  SECTION("negative control: a quarter of the budget in a burst leaves Teleop alone") {
    RtSite s;
    rtos::RealtimeRunner runner(s, rc);
    to_teleop(s, runner);
    s.slow_left.store(static_cast<int>(kBudget) / 4);
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    runner.stop();
    INFO("overruns " << runner.stats().counters.overruns);
    CHECK(s.slow_left.load() == 0);
    CHECK(s.stop_tick.load() == 0);
    CHECK(s.app.state() == SafetyState::Teleop);
  }
}
