// approach_speed Er carried, its deepening rate-bounded (README-field.md "Er"): the environment force does
// not kick up within one tick during a steady approach. Recomputed afresh every tick (er_rate = 0, the
// behaviour before issue 16's fix) the depth follows the approach speed within one tick and the force kicks:
// that is the negative control. (The depth shallows at once, so the force may fall within a tick.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "vf2/core/controller.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "scene_map_config.hpp"

using namespace vf2;
using vf2::field::MapConfig;
using vf2::field::OccupancyMap;

namespace {
using vf2::testing::scene_map_config;

struct Continuity {
  // N, largest rise of one capsule's environment force magnitude from one tick to the next (the kick), and
  // the largest fall (the depth shallows at once when the approach slows: reported, not bounded). The
  // magnitude: the direction also turns where the nearest point moves between the cloud's samples, as with a
  // fixed Er.
  double max_rise = 0.0, max_fall = 0.0;
  int force_ticks = 0;        // ticks with an environment force
};

// The arm pulled hard into the bridge's web from the start pose (the attraction saturated by a target
// ≈ 1 m inside the steel, as the campaign's operator did in seed 60), the shipped field (approach_speed,
// the field damping, K_f = 30 N); `rate` is er_rate. Forces of a capsule absent in a tick count as 0 N.
Continuity steady_approach(double rate) {
  const auto cloud = scene::default_bridge_cloud(20'000, 4);
  OccupancyMap map(scene_map_config(20'000));
  REQUIRE(map.load(cloud).status == Status::Ok);
  ControllerConfig cfg;
  cfg.vf2.er.mode = field::ErMode::ApproachSpeed;
  cfg.vf2.er.er_rate = rate;
  Controller c(cfg);
  StepInput in;
  in.targets.point = Vec3(2.3, 0.0, 1.1);  // beyond the web: every tick pulls the arm into the field
  Continuity out;
  std::array<double, field::kMaxCapsules> last{};
  for (int k = 0; k < 1500; ++k) {
    const auto& o = c.step(in, &map);
    REQUIRE(o.status == Status::Ok);
    std::array<Vec3, field::kMaxCapsules> now{};
    now.fill(Vec3::Zero());  // summed per capsule (one record each today)
    bool any = false;
    for (int i = 0; i < o.force_count; ++i) {
      const ForceRecord& r = o.forces[static_cast<std::size_t>(i)];
      if (r.kind != ForceKind::Repulsive) continue;
      now[static_cast<std::size_t>(r.capsule)] += r.wrench.tail<3>();
      any = true;
    }
    for (std::size_t i = 0; i < now.size(); ++i) {
      out.max_rise = std::max(out.max_rise, now[i].norm() - last[i]);
      out.max_fall = std::max(out.max_fall, last[i] - now[i].norm());
      last[i] = now[i].norm();
    }
    if (any) ++out.force_ticks;
  }
  return out;
}
}  // namespace

TEST_CASE("approach_speed: the environment force rises by at most K_f/10 per tick in a steady approach (carried Er)") {
  const Continuity carried = steady_approach(2.0);  // the shipped er_rate_mm_s = 2000
  const Continuity afresh = steady_approach(0.0);  // negative control: the depth recomputed every tick
  INFO("largest rise per tick: carried " << carried.max_rise << " N, afresh " << afresh.max_rise << " N; largest fall "
                                        << carried.max_fall << " / " << afresh.max_fall << " N; force ticks "
                                        << carried.force_ticks << " / " << afresh.force_ticks);
  REQUIRE(carried.force_ticks > 100);  // the field acted: not vacuous
  REQUIRE(afresh.force_ticks > 100);
  // The bound: K_f / 10 per tick (3 N at the default 30 N) — the field still rises from 0 to K_f within 10 ms.
  // Measured (2026-12-21): carried 1.23 N (largest fall 6.8 N); afresh 25.4 N (0.98 → 26.4 → 2.4 N in two ticks: seed 60's kick).
  const double bound = 0.1 * ControllerConfig{}.vf2.k_f;
  CHECK(carried.max_rise <= bound);
  CHECK(afresh.max_rise > bound);
}
