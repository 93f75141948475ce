// The oscillation invariant (vf2/hil/oscillation.hpp) as a specification: sustained swings above the
// threshold in a field fire it; slow strokes, small chatter, swings outside a field and J7 do not. The
// negative control on the real controller is fig-4-15-kf's thesis-Er run (test_fig_scenarios.cpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "vf2/hil/oscillation.hpp"

using vf2::JointVec;
using vf2::hil::OscillationMonitor;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// `ticks` of 1 ms with joint `j` at amplitude·sin(2π f t).
OscillationMonitor run(int j, double amplitude, double hz, int ticks, bool in_field = true) {
  OscillationMonitor m;
  for (int t = 0; t < ticks; ++t) {
    JointVec qd = JointVec::Zero();
    qd[j] = amplitude * std::sin(2 * kPi * hz * t * 1e-3);
    m.step(static_cast<std::uint64_t>(t), qd, in_field);
  }
  return m;
}
}  // namespace

TEST_CASE("oscillation: 4 Hz swings of 100 °/s in a field fire it on the joint that swings") {
  const OscillationMonitor m = run(4, 100 * kDeg, 4.0, 2000);
  CHECK(m.oscillating());
  CHECK(m.worst_joint() == 4);
  CHECK(m.worst_reversals() == 15);  // a reversal every 125 ms, each seen on the first tick past the zero: 126 … 1876
  CHECK(m.first_tick() == 1501);     // the 12th
  CHECK(m.worst_tick() == 1876);
  CHECK(m.field_ticks() == 2000);
}

TEST_CASE("oscillation: what must not fire it") {
  // 3 Hz fires (12 reversals 167 ms apart span 1.83 s < 2 s); 2.5 Hz does not (10 in any 2 s).
  CHECK(run(1, 100 * kDeg, 3.0, 4000).oscillating());
  CHECK_FALSE(run(1, 100 * kDeg, 2.5, 4000).oscillating());
  CHECK(run(1, 100 * kDeg, 2.5, 4000).worst_reversals() == 10);
  // The operator's strokes (0.4 Hz) at 120 °/s.
  CHECK(run(0, 120 * kDeg, 0.4, 5000).worst_reversals() == 2);
  // Chatter below the threshold, however fast (30 °/s at 8 Hz).
  CHECK(run(2, 30 * kDeg, 8.0, 3000).worst_reversals() == 0);
  // The same swing outside any field: not counted, and nothing measured.
  const OscillationMonitor free = run(4, 100 * kDeg, 4.0, 2000, false);
  CHECK_FALSE(free.oscillating());
  CHECK(free.field_ticks() == 0);
  CHECK(free.worst_joint() == -1);
  // J7 (the stream length) is not a swing of the arm.
  CHECK_FALSE(run(6, 100 * kDeg, 4.0, 2000).oscillating());
}

TEST_CASE("oscillation: its failure names the joint, the count and the threshold") {
  const OscillationMonitor m = run(1, 100 * kDeg, 4.0, 2000);
  CHECK(vf2::hil::oscillation_text(m) ==
        "sustained oscillation in a field: J2 reversed its speed 15 times within 2.0 s (each swing above 40 °/s; "
        "allowed fewer than 12), last at tick 1876");
}
