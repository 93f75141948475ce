#pragma once
// A sim world brought to Teleop with the grip held still, for fault tests.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "vf2/hil/sim_world.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace sim_test {

using namespace vf2;
using namespace vf2::boards;
using namespace vf2::hil;  // SimWorld, the scenarios (moved from boards/sim to hil/)
using hal::Nanoseconds;
inline constexpr Nanoseconds kMs = hal::kNsPerMs;

struct Rig {
  explicit Rig(const std::string& name, std::size_t points = 20'000,
               const runtime::AppParams& params = default_app_params()) {
    opt.out_dir = (std::filesystem::temp_directory_path() / ("vf2_sim_test_" + name)).string();
    opt.live_status = false;
    w = std::make_unique<SimWorld>(opt, scene::default_bridge_cloud(points, 3), params);
    w->script = [this](Nanoseconds now) {
      mocks::MockFalcon& f = w->board->falcon_mock();
      if (now < 600 * kMs) f.set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * static_cast<double>(now) / 600e6)));
      f.set_buttons(enable ? 0x1 : 0x0);
    };
  }
  Nanoseconds now() const { return w->clock.now(); }
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      w->step_once();
      if (w->app->stats().ticks % 1024 == 0) (void)w->telemetry->drain();
    }
  }
  bool run_until(SafetyState s, int max_ms) {
    for (int i = 0; i < max_ms; ++i) {
      run_ms(1);
      if (w->app->state() == s) return true;
    }
    return false;
  }
  void to_teleop() {
    run_ms(700);
    w->app->request(runtime::Request::Reset);
    REQUIRE(run_until(SafetyState::Ready, 500));
    w->app->request(runtime::Request::Teleop);
    REQUIRE(run_until(SafetyState::Teleop, 50));
  }
  ScenarioOptions opt;
  std::unique_ptr<SimWorld> w;
  bool enable = true;
};

}  // namespace sim_test
