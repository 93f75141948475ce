// fig-4-15-kf: the haptic cursor pulled behind a wall, with K_f from (4.36) and with a K_f that violates
// it (thesis §4.3, Eqs. (4.31)–(4.36), Fig. 4.15), through the real drivers and the mocks in lockstep.
// A wall (the plane x = 0.98 m, 2.0 × 1.5 m, 20,000 points) stands in front of the arm. In Teleop the
// simulated operator pulls the cursor in 1 s to (1.48, 0, 0.77) m — 0.5 m behind the wall — and holds
// it there; the operator sees the cursor, so its hand goes where the inverse of the workspace mapping
// (4.25)–(4.26) puts that aim (as the operator model does), whatever force it feels (a stiff hand).
// Three runs, one SimWorld each:
//   kf_4_36 — K_f = K_s·K_att·d²/(13.8·Er) of (4.36) with d = 0.5 m and Er = Er_min (the smallest field
//             depth, the strictest bound): the field's energy (4.35) exceeds the attraction's (4.32);
//   kf_low  — K_f = 0.2·K_att1, far below (4.36) and below the attraction's own limit;
//   kf_4_36_approach — kf_4_36 with er_mode = approach_speed (ours, core/README-field.md): each force's Er
//             follows its link's approach speed instead of ‖ṗ_e‖ (3.54), so the stiff field dissipates.
// Pass (as the core tests "scenario 4" and "4b"): with (4.36) no link enters its D_min (minimum clearance
// > 0); with the violating K_f a link breaks through (minimum clearance < 0); with approach_speed no link
// enters D_min and the arm is settled (joint speeds J1–J6 < 20 °/s over the last 500 ms; (3.54) keeps it
// swinging at 100+ °/s); no overrun in any.
// Full: 4 s holding the cursor behind the wall; quick (CI): 1 s.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "scenario_figs_support.hpp"
#include "vf2/core/field/forces.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

namespace vf2::hil {
namespace {

using figs::kMs;
using figs::kS;
using figs::Nanoseconds;

struct WallRun {
  figs::RunResult run;
  double k_f = 0.0;
  double min_clearance_m = 1e9;      // smallest capsule clearance (negative: inside D_min)
  double max_spot_x = -1e9;          // how far the blasting spot (the stream's end) got
  double max_tip_x = -1e9;           // how far the nozzle tip got toward / past the wall
  double max_cursor_x = -1e9;
  double cursor_spot_distance = 0.0;  // at the end
  double hold_clearance_min = 1e9, hold_clearance_max = -1e9;  // link clearance while held (m)
  double hold_max_joint_speed = 0.0;  // rad/s, joints 1–6, while held
  double settled_max_joint_speed = 0.0;  // rad/s, joints 1–6, over the last 500 ms
  double hold_speed_sum = 0.0;        // the spot's speed while the cursor is held behind the wall
  std::uint64_t hold_samples = 0;
  [[nodiscard]] double hold_speed() const { return hold_samples ? hold_speed_sum / static_cast<double>(hold_samples) : 0.0; }
  bool teleop = false;
};

WallRun wall_run(const ScenarioOptions& opt, const std::string& name, const std::vector<MapPoint>& cloud, double k_f,
                 const Vec3& goal, field::ErMode er_mode) {
  WallRun wr;
  wr.run.name = name;
  wr.k_f = k_f;
  runtime::AppParams params = hil::default_app_params();
  params.controller.vf2.k_f = k_f;
  params.controller.vf2.er.mode = er_mode;
  SimWorld world(figs::run_options(opt, name), cloud, params);

  const figs::BringUp bring_up{};
  const Nanoseconds pull = 1000 * kMs;
  // Quick: 2 s, the oscillation window (the negative control needs one whole window held behind the wall).
  const Nanoseconds hold = opt.quick ? 2000 * kMs : 4000 * kMs;
  Nanoseconds teleop_at = -1;
  Vec3 aim_from = Vec3::Zero();
  bool enable = false;
  world.script = [&](Nanoseconds now) {
    mocks::MockFalcon& falcon = world.board->falcon_mock();
    bring_up.tick(world, now);
    if (now >= bring_up.enable) enable = true;
    if (now == bring_up.first_request) world.app->request(runtime::Request::Teleop);
    if (world.app->state() == SafetyState::Teleop) {
      const auto& mapping = world.app->haptic_loop().mapper();
      if (teleop_at < 0) {
        teleop_at = now;
        aim_from = mapping.state().cursor_world;  // the cursor starts on the spot
      }
      const double f = std::min(1.0, static_cast<double>(now - teleop_at) / static_cast<double>(pull));
      const Vec3 aim = aim_from + f * (goal - aim_from);
      // The inverse of (4.25)–(4.26) with the mapping the operator sees this tick, kept inside the
      // device's workspace (the edge motion (4.29) then carries the origin along).
      Vec3 grip = mapping.to_device(aim - mapping.state().origin_world) / mapping.state().k_sc;
      const double reach = 0.95 * mapping.params().workspace_radius_m;
      if (grip.norm() > reach) grip *= reach / grip.norm();
      falcon.set_grip_position(grip);
    }
    falcon.set_buttons(enable ? 0x1 : 0x0);
  };
  const Nanoseconds limit = bring_up.first_request + 200 * kMs + pull + hold;
  world.run(limit, [&](Nanoseconds now) {
    if (world.app->state() != SafetyState::Teleop) return false;
    wr.teleop = true;
    const StepOutput& o = world.app->step_output();
    for (int c = 0; c < params.controller.capsules.count; ++c) {
      const auto i = static_cast<std::size_t>(c);
      if (o.obstacle_found[i]) wr.min_clearance_m = std::min(wr.min_clearance_m, o.clearance[i]);
    }
    wr.max_spot_x = std::max(wr.max_spot_x, o.end_effector.p.x());
    Vec3 tip_a, tip_b;
    world.app->controller().capsule_axis(params.controller.capsules.count - 1, tip_a, tip_b);  // the nozzle tip
    wr.max_tip_x = std::max(wr.max_tip_x, std::max(tip_a.x(), tip_b.x()));
    const Vec3 cursor = world.app->haptic_loop().mapper().state().cursor_world;
    wr.max_cursor_x = std::max(wr.max_cursor_x, cursor.x());
    wr.cursor_spot_distance = (cursor - o.end_effector.p).norm();
    if (teleop_at >= 0 && now > teleop_at + pull) {
      double c_min = 1e9;
      for (int c = 0; c < params.controller.capsules.count; ++c)
        if (o.obstacle_found[static_cast<std::size_t>(c)]) c_min = std::min(c_min, o.clearance[static_cast<std::size_t>(c)]);
      if (c_min < 1e8) {
        wr.hold_clearance_min = std::min(wr.hold_clearance_min, c_min);
        wr.hold_clearance_max = std::max(wr.hold_clearance_max, c_min);
      }
      wr.hold_speed_sum += o.end_effector_speed;
      wr.hold_max_joint_speed = std::max(wr.hold_max_joint_speed, o.qd.head<6>().cwiseAbs().maxCoeff());
      if (now > limit - 500 * kMs)
        wr.settled_max_joint_speed = std::max(wr.settled_max_joint_speed, o.qd.head<6>().cwiseAbs().maxCoeff());
      ++wr.hold_samples;
    }
    return false;
  });
  wr.run.obstacle_seen = world.app->stats().min_clearance < 1e8;
  world.finish(wr.run.summary);
  return wr;
}

}  // namespace

ScenarioSummary run_fig_4_15_kf(const ScenarioOptions& opt) {
  using namespace figs;
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "fig-4-15-kf";

  // The wall stands 50 mm in front of the nozzle tip capsule at the zero pose (the tip capsule reaches
  // x = 0.898 + 0.030 m), the goal 0.5 m behind it at the zero pose's spot height (0.76 m) + 10 mm.
  constexpr double kWallX = 0.98;
  scene::Scene s;
  s.rectangle("wall", Vec3(kWallX, -1.0, 0.12), Vec3(0, 2.0, 0), Vec3(0, 0, 1.5));
  constexpr std::size_t kPoints = 20'000;
  const std::vector<MapPoint> cloud = s.sample(kPoints, opt.seed);
  const Vec3 goal(1.48, 0.0, 0.77);  // the cursor's goal, 0.5 m behind the wall

  const field::Vf2Params p = default_app_params().controller.vf2;
  constexpr double kSeparation = 0.5;  // ‖p_e − p_t‖ of (4.36): how far behind the wall the cursor is pulled
  const double kf_436 = field::min_repulsive_gain(p.attractive.k_att1, p.attractive.k_s, kSeparation, p.er.er_min);
  const double kf_low = 0.2 * p.attractive.k_att1;

  // The thesis's (3.54) for the figure's two runs; the shipped approach_speed beside them.
  const field::ErMode thesis_er = field::ErMode::EndEffectorSpeed;
  WallRun held = wall_run(opt, "kf_4_36", cloud, kf_436, goal, thesis_er);
  WallRun broke = wall_run(opt, "kf_low", cloud, kf_low, goal, thesis_er);
  WallRun settled = wall_run(opt, "kf_4_36_approach", cloud, kf_436, goal, field::ErMode::ApproachSpeed);
  broke.run.intrusion_expected = true;
  // The oscillation invariant's negative control: (3.54) in the stiff wall must be flagged (else the
  // invariant could not fail); the shipped approach_speed must not (SimWorld::finish fails it then).
  held.run.oscillation_expected = true;
  combine_runs(opt, {held.run, broke.run, settled.run}, sum);
  const OscillationParams osc{};
  if (held.run.summary.oscillation_reversals < osc.reversals)
    sum.failures.push_back("negative control: with (3.54) in the stiff wall the oscillation invariant did not fire (worst " +
                           std::to_string(held.run.summary.oscillation_reversals) + " reversals in 1 s, needs " +
                           std::to_string(osc.reversals) + ")");

  for (const WallRun* r : {&held, &broke, &settled})
    if (!r->teleop) sum.failures.push_back(r->run.name + ": the controller never reached Teleop");
  if (!(held.min_clearance_m > 0.0))
    sum.failures.push_back("with K_f of (4.36) a link entered its D_min (minimum clearance " +
                           std::to_string(held.min_clearance_m * 1e3) + " mm)");
  if (!(broke.min_clearance_m < 0.0))
    sum.failures.push_back("with K_f violating (4.36) no link broke through (minimum clearance " +
                           std::to_string(broke.min_clearance_m * 1e3) + " mm)");
  constexpr double kSettledJointSpeed = 20.0 * kDegToRad;
  if (!(settled.min_clearance_m > 0.0))
    sum.failures.push_back("with K_f of (4.36) and approach_speed a link entered its D_min (minimum clearance " +
                           std::to_string(settled.min_clearance_m * 1e3) + " mm)");
  if (!(settled.settled_max_joint_speed < kSettledJointSpeed))
    sum.failures.push_back("with approach_speed the arm did not settle at the wall (largest joint speed over the last "
                           "500 ms " + std::to_string(settled.settled_max_joint_speed / kDegToRad) + " °/s, allowed < 20)");
  if (!(held.max_cursor_x > kWallX + 0.4))
    sum.failures.push_back("the cursor was not pulled behind the wall (max x " + std::to_string(held.max_cursor_x) + " m)");
  if (sum.overruns > 0) sum.failures.push_back(std::to_string(sum.overruns) + " overrun(s)");
  // Each run's figures in summary.json (the README is written from them).
  for (const WallRun* r : {&held, &broke, &settled}) {
    sum.figures.emplace_back(r->run.name + ".k_f_n", r->k_f);
    sum.figures.emplace_back(r->run.name + ".min_clearance_mm", r->min_clearance_m * 1e3);
    sum.figures.emplace_back(r->run.name + ".hold_max_joint_speed_deg_s", r->hold_max_joint_speed / kDegToRad);
    sum.figures.emplace_back(r->run.name + ".settled_max_joint_speed_deg_s", r->settled_max_joint_speed / kDegToRad);
    sum.figures.emplace_back(r->run.name + ".oscillation_reversals", static_cast<double>(r->run.summary.oscillation_reversals));
  }

  constexpr double kKgf = 9.80665;
  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# fig-4-15-kf — the cursor pulled behind a wall, K_f from (4.36) and below it (thesis §4.3, Fig. 4.15)\n\n"
                 "Wall x = %.2f m (2.0 × 1.5 m, %zu points). Teleop: the simulated operator pulls the cursor in 1 s to "
                 "(%.2f, %.2f, %.2f) m, %.1f m behind the wall, and holds it %.1f s; lockstep 1 kHz through the real "
                 "drivers and the mocks. (4.36): K_f ≥ K_s·K_att·d²/(13.8·Er) with K_s = %.0f 1/m, K_att = %.1f N, "
                 "d = %.1f m, Er = Er_min = %.0f mm.\n\n"
                 "| run | K_f | minimum clearance to D_min | clearance while held | nozzle tip's largest x | spot's largest x | cursor–spot "
                 "distance at the end | spot's mean speed while held | largest joint speed while held | … over the last 500 ms "
                 "| joint speed reversals > 40 °/s in 2 s (worst joint) | haptic force | thesis (Fig. 4.15) |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
                 kWallX, kPoints, goal.x(), goal.y(), goal.z(), kSeparation,
                 static_cast<double>(opt.quick ? 2000 : 4000) * 1e-3, p.attractive.k_s, p.attractive.k_att1, kSeparation,
                 p.er.er_min * 1e3);
    for (const WallRun* r : {&held, &broke, &settled})
      std::fprintf(md,
                   "| %s | %.1f N | %.1f mm | %.0f – %.0f mm | %.3f m | %.3f m | %.3f m | %.0f mm/s | %.0f °/s | %.0f °/s "
                   "| %u (%s)%s | %.2f – %.2f kgf | %s |\n",
                   r->run.name.c_str(), r->k_f, r->min_clearance_m * 1e3, r->hold_clearance_min * 1e3,
                   r->hold_clearance_max * 1e3, r->max_tip_x, r->max_spot_x,
                   r->cursor_spot_distance, r->hold_speed() * 1e3, r->hold_max_joint_speed / kDegToRad,
                   r->settled_max_joint_speed / kDegToRad, r->run.summary.oscillation_reversals,
                   r->run.summary.oscillation_joint >= 0 ? ("J" + std::to_string(r->run.summary.oscillation_joint + 1)).c_str() : "none",
                   r->run.summary.oscillation_reversals >= osc.reversals ? " **oscillating**" : "",
                   r->run.summary.haptic_force_min_n / kKgf, r->run.summary.haptic_force_max_n / kKgf,
                   r == &broke ? "(b) the manipulator breaks through" : "(a) the manipulator cannot penetrate the wall");
    std::fprintf(md,
                 "\nWith K_f of (4.36) (≈ 70 × K_att1) the smallest clearance is the parked pose's at the start of Teleop; "
                 "once the cursor is behind the wall the field throws the arm back and holds it well off the wall, "
                 "but NOT at rest with the field depth of (3.54): the arm oscillates in the field (clearance while "
                 "held, spot and joint speeds; mostly J2 and J5). (3.54) scales Er with ‖ṗ_e‖ whichever way the arm "
                 "moves, so the field is as deep while the arm is thrown back as while it closes in and keeps pushing: "
                 "it pumps energy. kf_4_36_approach is the same K_f with er_mode = approach_speed (ours): each "
                 "force's Er follows its own link's approach speed, the field is deep only while closing in and "
                 "dissipates; the arm settles against the field (a chatter of a few °/s from the sampled surface "
                 "remains). With the violating K_f the nozzle settles a few mm inside D_min, at rest.\n"
                 "\nThe spot is the end of the blast stream, whose length (J7) is free in Teleop: it can reach past the "
                 "wall while the nozzle stays in front of it; the clearance is the links' (nozzle included).\n\n"
                 "Thesis: the haptic forces of (a) and (b) are about the same amplitude (the attraction is limited by "
                 "K_att through δ_a in both).\n\nOverruns %llu.\n\n"
                 "Pass: minimum clearance > 0 with (4.36), < 0 with the violating K_f; with approach_speed > 0 and "
                 "joint speeds < 20 °/s over the last 500 ms; the cursor pulled behind the wall, no overrun. "
                 "Result: **%s**.\n\n"
                 "Plots: ee_trajectory.png (spot and cursor against the wall), clearance.png, haptic_force.png.\n",
                 static_cast<unsigned long long>(sum.overruns), sum.failures.empty() ? "PASSED" : "FAILED");
  }
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
