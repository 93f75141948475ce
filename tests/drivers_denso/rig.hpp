#pragma once
// A DensoLink wired to a MockDenso through an in-memory pipe, stepped on a lockstep clock.
#include <cmath>

#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/mocks/mock_denso.hpp"

namespace denso_test {

using vf2::hal::Nanoseconds;
inline constexpr Nanoseconds kUs = 1'000;
inline constexpr Nanoseconds kMs = 1'000'000;
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

inline vf2::config::RobotLinkConfig link_config(std::uint32_t baud, vf2::config::RobotLinkMode mode,
                                                double period_s) {
  vf2::config::RobotLinkConfig c;
  c.port = "memory";
  c.baud = baud;
  c.mode = mode;
  c.period_s = period_s;
  c.speed_override = 1.0;
  return c;
}

inline vf2::mocks::MockDensoConfig mock_config(std::uint32_t baud) {
  vf2::mocks::MockDensoConfig m;
  m.baud = baud;
  return m;
}

struct Rig {
  Rig(const vf2::config::RobotLinkConfig& lc, const vf2::mocks::MockDensoConfig& mc)
      : mock(pipe.device(), mc), link(pipe.host(), lc) {
    (void)pipe.device().open();
  }
  // Host first, then the robot, every `dt`, until `until`; `each` runs after every step.
  template <typename F>
  void run_until(Nanoseconds until, Nanoseconds dt, F&& each) {
    while (now < until) {
      now += dt;
      link.poll(now);
      mock.step(now);
      each();
    }
  }
  void run_until(Nanoseconds until, Nanoseconds dt = 10 * kUs) {
    run_until(until, dt, [] {});
  }
  void run_for(Nanoseconds d, Nanoseconds dt = 10 * kUs) { run_until(now + d, dt); }

  vf2::hal::MemoryBytePipe pipe;
  vf2::mocks::MockDenso mock;
  vf2::drivers::denso::DensoLink link;
  Nanoseconds now = 0;
};

}  // namespace denso_test
