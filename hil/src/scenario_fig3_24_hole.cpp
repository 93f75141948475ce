// fig-3-24-hole: through the hole of a plate to targets 2, 3 and 4 (thesis §3.7.2.1, Figs. 3.24–3.25),
// through the real drivers and the mocks in lockstep. A 1.2 × 1.0 m plate stands across the workspace at
// x = 1.13 m with a hole of radius 220 mm centred on (1.13, 0, 0.82) (the core test's scene, placed relative to
// the arm's distal links like BridgeLayout). Only the four targets
// are given; PathFollow glides the target from one to the next along a straight line and rests it there
// (the core test glides each in 2 s and holds it 3 s); the path the arm takes is its own — attraction,
// the 3D-VF² fields and force control. Desired stream direction (1, 0, 0.15) with a free stream length:
// the blast stream reaches through the hole while the nozzle and wrist stay clear of its rim.
//
// Pass (as the core test "scenario 1"): at the end of each rest the spot is within 30 mm of its target;
// for targets 2–4 the spot is beyond the plate (x > 1.13 m) and the blast stream (nozzle tip → spot) crosses
// the plate's plane inside the hole (the stream is not in any field: without this check a spot behind the
// solid plate "passed" — found by the negative control below); no intrusion into any D_min; no overrun.
// Full: glides at 0.1 m/s, 3 s rests. Quick (CI): glides at 0.4 m/s, 1 s rests.
// Negative control (issue 16) "targets-behind-plate": targets 2–4 moved 450 mm sideways (+y), behind the
// plate's solid part, 150 mm or more from the hole's rim: the fields keep the arm in front, the free stream
// length still reaches the spot — through steel — so "through the hole" must fail
// (tests/boards_sim/test_negative_controls.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "scenario_figs_support.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {

ScenarioSummary run_fig_3_24_hole(const ScenarioOptions& opt) {
  using namespace figs;
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "fig-3-24-hole";

  constexpr double kPlateX = 1.13, kHoleRadius = 0.22;
  const Vec3 hole_centre(kPlateX, 0.0, 0.82);
  scene::Scene s;
  s.plate_with_hole("plate", Vec3(kPlateX, -0.6, 0.32), Vec3(0, 1.2, 0), Vec3(0, 0, 1.0), hole_centre, kHoleRadius);
  constexpr std::size_t kPoints = 20'000;
  const std::vector<MapPoint> cloud = s.sample(kPoints, opt.seed);

  runtime::AppParams params = default_app_params();
  params.path_speed = opt.quick ? 0.4 : 0.1;
  const Nanoseconds rest = opt.quick ? 1000 * kMs : 3000 * kMs;
  SimWorld world(opt, cloud, params);

  std::vector<Vec3> targets{Vec3(0.98, 0.0, 0.80), Vec3(1.33, 0.0, 0.84), Vec3(1.33, 0.08, 0.90),
                            Vec3(1.33, -0.08, 0.78)};
  if (negative_control(opt, sum) == "targets-behind-plate")
    for (std::size_t k = 1; k < targets.size(); ++k) targets[k].y() += 0.45;
  const Vec3 direction = Vec3(1, 0, 0.15).normalized();
  const double stream = params.path_stream_length;
  std::vector<PathLeg> legs;
  Vec3 from = world.app->controller().output().end_effector.p;  // point 1 of the figure: where the spot starts
  for (const Vec3& t : targets) {
    legs.push_back(PathLeg{{Waypoint{from, direction, stream}, Waypoint{t, direction, stream}}, rest});
    from = t;
  }
  PathLegs seq(world, legs);
  struct Reached {
    double error_m = 0.0, spot_x = 0.0, tip_x = 0.0;
    double crossing_from_hole_m = -1.0;  // where the stream crosses x = plate: distance from the hole's centre (-1: no crossing)
    bool measured = false;
  };
  std::vector<Reached> reached(targets.size());
  seq.on_leg_end = [&](std::size_t k, Nanoseconds) {
    const Controller& c = world.app->controller();
    Reached& r = reached[k];
    r.error_m = (c.output().end_effector.p - targets[k]).norm();
    r.spot_x = c.output().end_effector.p.x();
    Vec3 tip_a, tip_b;
    c.capsule_axis(c.config().capsules.count - 1, tip_a, tip_b);  // the nozzle tip capsule
    r.tip_x = tip_b.x();
    const Vec3 spot = c.output().end_effector.p;
    if (tip_b.x() < kPlateX && spot.x() > kPlateX) {  // the stream crosses the plate's plane
      const Vec3 at = tip_b + (spot - tip_b) * ((kPlateX - tip_b.x()) / (spot.x() - tip_b.x()));
      r.crossing_from_hole_m = (at - hole_centre).norm();
    }
    r.measured = true;
  };
  world.script = [&seq](Nanoseconds now) { seq.tick(now); };
  double glide = 0.0;
  for (const PathLeg& l : legs) glide += (l.points[1].position - l.points[0].position).norm();
  const Nanoseconds limit = BringUp{}.first_request +
                            static_cast<Nanoseconds>((glide / params.path_speed + 0.5 * static_cast<double>(targets.size())) * 1e9) +
                            static_cast<Nanoseconds>(targets.size()) * rest;
  world.run(limit, [&seq](Nanoseconds) { return seq.done(); });
  world.finish(sum);
  for (const std::string& f : seq.failures) sum.failures.push_back(f);

  constexpr double kTolerance = 0.03;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const Reached& r = reached[k];
    const std::string who = "target " + std::to_string(k + 1);
    if (!r.measured) {
      sum.failures.push_back(who + ": not reached (the run ended first)");
      continue;
    }
    if (!(r.error_m < kTolerance))
      sum.failures.push_back(who + ": the spot ended " + std::to_string(r.error_m * 1e3) + " mm from it (limit 30 mm)");
    if (k > 0 && !(r.spot_x > kPlateX)) sum.failures.push_back(who + ": the spot is not beyond the plate");
    if (k > 0 && r.crossing_from_hole_m > kHoleRadius)
      sum.failures.push_back(who + ": the blast stream crosses the plate " + std::to_string(r.crossing_from_hole_m * 1e3) +
                             " mm from the hole's centre, outside the hole (radius 220 mm): through steel");
  }
  for (std::size_t k = 0; k < targets.size(); ++k)  // the figures in summary.json (the README is written from them)
    sum.figures.emplace_back("target_" + std::to_string(k + 1) + ".spot_error_mm",
                             reached[k].measured ? reached[k].error_m * 1e3 : std::nan(""));
  if (!(sum.min_clearance_m > 0.0)) sum.failures.push_back("a link touched its D_min (minimum clearance ≤ 0)");
  if (sum.overruns > 0) sum.failures.push_back(std::to_string(sum.overruns) + " overrun(s)");

  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# fig-3-24-hole — through the hole of a plate to targets 2, 3, 4 (thesis §3.7.2.1, Figs. 3.24–3.25)\n\n"
                 "Plate 1.2 × 1.0 m at x = %.2f m with a hole of radius %.0f mm centred on (%.2f, %.2f, %.2f) m (%zu points). "
                 "PathFollow glides the target between the four points at %.0f mm/s and rests it %.1f s on each; "
                 "stream direction (1, 0, 0.15), free stream length; lockstep 1 kHz through the real drivers and "
                 "the mocks.\n\n| target | position (m) | spot error after the rest | spot x | nozzle tip x | stream "
                 "crosses the plate, from the hole's centre |\n|---|---|---|---|---|---|\n",
                 kPlateX, 1e3 * kHoleRadius, hole_centre.x(), hole_centre.y(), hole_centre.z(), kPoints,
                 params.path_speed * 1e3, static_cast<double>(rest) * 1e-9);
    for (std::size_t k = 0; k < targets.size(); ++k)
      std::fprintf(md, "| %zu | (%.2f, %.2f, %.2f) | %.1f mm | %.3f m | %.3f m | %s |\n", k + 1, targets[k].x(),
                   targets[k].y(), targets[k].z(), reached[k].error_m * 1e3, reached[k].spot_x, reached[k].tip_x,
                   reached[k].crossing_from_hole_m < 0 ? "— (no crossing)"
                                                       : (std::to_string(static_cast<int>(reached[k].crossing_from_hole_m * 1e3 + 0.5)) + " mm").c_str());
    std::fprintf(md,
                 "\nThe spot is the end of the blast stream, whose length (J7) is free here: the stream reaches "
                 "through the hole while the nozzle and the wrist stay in front of the plate, clear of its rim "
                 "(with the stream held short the nozzle does not fit through inside its fields; core test "
                 "\"scenario 1\", README-field.md).\n"
                 "\n| figure | ours | thesis |\n|---|---|---|\n"
                 "| targets reached beyond the plate | %d of 3 | 3 of 3 (Fig. 3.24) |\n"
                 "| minimum clearance to D_min | %.1f mm | no collision (Fig. 3.24) |\n"
                 "| intrusions into D_min | %llu ticks | — |\n| overruns | %llu | — |\n\n"
                 "Pass: every spot within 30 mm of its target after the rest, targets 2–4 beyond the plate with the "
                 "stream through the hole (≤ 220 mm from its centre where it crosses the plate), no intrusion, no "
                 "overrun. Result: **%s**.\n\n"
                 "Plots: ee_trajectory.png (Fig. 3.24 style), joints_run.png (Fig. 3.25 style), ee_speed.png.\n",
                 static_cast<int>(std::count_if(reached.begin() + 1, reached.end(),
                                                [&](const Reached& r) { return r.measured && r.error_m < kTolerance && r.spot_x > kPlateX; })),
                 sum.min_clearance_m * 1e3, static_cast<unsigned long long>(sum.intrusions),
                 static_cast<unsigned long long>(sum.overruns), sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
