// table-5-8-hfsc: the HFSC experiment of thesis §5.4.2 (Tables 5.7 and 5.8, Figs. 5.34–5.46).
// A circular track r_b = 375 mm on a vertical wall in front of the robot, widths φ = 20/40/60/80 mm,
// joint damping β1/β2/β3 (DESIGN.md §5), with and without HFSC, several seeds. The simulated operator
// (core/haptic/operator_model.hpp) holds the grip of the MOCK Falcon, which the REAL FalconDevice
// driver reads and drives over the in-memory FTDI wire of the sim board; the real HapticLoop maps the
// grip to the cursor, makes the spring and HFSC forces, and the force goes back to the mock Falcon,
// whose motor torques are what the operator feels.
//
// The virtual robot is stood in for by its damped joints 1–3 (the thesis's test controls only those,
// with viscous damping as the resistant force, §5.4.2.1): a first-order plant β_c·ṗ_e = F_att per
// world axis, with β_c = β_j / L_j² — wall-horizontal motion (world y) is J1's at lever arm
// L1 = 1.2 m (the wall's distance), vertical motion (z) and depth (x) are J2/J3's at L2 = 1.0 m.
// (The full VF² controller is not in this loop: no obstacles near a wall track, and it keeps the
// 120 runs cheap enough for CI.)
// σ is (5.12) of the end-effector distance r_a about r_b; IP is (5.4) with the mean end-effector speed.
//
// What the simulated operator builds in (so what this scenario can and cannot show; issue 16): its scatter
// σ_op = b·v/(G_x·Z_ac) + k_pw·F·v + σ0 GROWS WITH ITS SPEED by construction (the steering law (5.22) solved
// for σ, plus (5.19)), and ANY force against its motion slows it (v = v_pref·F_push/(F_push + F_opp)); the
// plant is a first-order stand-in. HFSC's resistance therefore lowers σ here largely because the model
// says slower is more accurate — the thesis's finding is an input, not a discovery. What the scenario does
// test: that the real HFSC force (5.24)–(5.26), through the real driver and the mock Falcon's wire, acts
// against the motion above the XHM speed strongly enough to slow this operator by the margin that matters.
// Negative control "flat-scatter": an operator whose scatter does NOT fall with speed (σ_op fixed at the
// scatter it has at its free speed; the same speeds and the same slowing by force): the scenario must then
// NOT claim an improvement (test_negative_controls.cpp).
//
// Pass ("HFSC improves σ"): the mean σ over the seeds with HFSC is at least 10 % below the mean σ without it
// in every width at β1, β2 and β3 (a bare "below" would be claimed by chance in about half the cells of an
// operator where HFSC does nothing: the 10 % margin is what the flat-scatter control must not reach).
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>
#include <utility>

#include "scenario_common.hpp"
#include "vf2/hil/scenario.hpp"
#include "vf2/hil/board.hpp"
#include "vf2/core/haptic/haptic_loop.hpp"
#include "vf2/core/haptic/human_factors.hpp"
#include "vf2/core/haptic/operator_model.hpp"

namespace vf2::hil {
namespace {

using hal::Nanoseconds;
constexpr Nanoseconds kTick = hal::kNsPerMs;  // 1 kHz haptic loop
constexpr double kDt = 1e-3;
constexpr std::array<double, 4> kWidths = {0.020, 0.040, 0.060, 0.080};
// DESIGN.md §5 / thesis §5.4.2.1: β1 / β2 / β3 of joints 1–3, N·m·s/rad.
constexpr std::array<std::array<double, 3>, 3> kBeta = {{{0.2, 0.35, 0.35}, {0.4, 0.7, 0.7}, {0.8, 1.4, 1.4}}};
constexpr double kLeverJ1 = 1.2, kLeverJ23 = 1.0;  // m
constexpr double kImprovement = 0.9;  // σ_with / σ_without at most this in every cell: "HFSC improves σ"
// Table 5.8 (σ, mm) and Table 5.7 (IP averages), [level][width]: without / with HFSC.
constexpr double kThesisSigmaOff[3][4] = {{19.1, 16.3, 21.4, 24.2}, {11.3, 12.8, 16.3, 16.2}, {9.5, 11.8, 14.5, 19.0}};
constexpr double kThesisSigmaOn[3][4] = {{8.5, 10.0, 14.3, 13.7}, {6.5, 5.4, 8.9, 9.7}, {6.2, 6.3, 10.1, 8.0}};
constexpr double kThesisIpOff[3][4] = {{6.5, 14.6, 20.8, 22.2}, {9.4, 17.2, 19.1, 21.0}, {11.0, 17.8, 19.0, 18.6}};
constexpr double kThesisIpOn[3][4] = {{14.9, 22.1, 24.6, 25.3}, {12.0, 18.3, 19.9, 20.4}, {11.1, 14.0, 14.4, 16.7}};

struct CaseResult {
  double sigma_m = 0, speed = 0, ip = 0, hfsc_fraction = 0, force_mean_N = 0;
  bool device_ok = false;
};

haptic::HapticLoopParams loop_params(bool hfsc, double width) {
  haptic::HapticLoopParams hp;
  hp.device = haptic::DeviceKind::ThreeDof;
  hp.workspace.scaling_enabled = false;  // k_sc fixed at 25 (§5.4.2)
  hp.workspace.drifting_enabled = false;
  hp.workspace.edge_motion_enabled = false;
  hp.workspace.k_sc_initial = 25.0;
  hp.workspace.yaw_rad = kPi / 2;    // the camera looks along +x at the wall: device x → world y
  hp.workspace.pitch_rad = kPi / 2;  // device y → world z (up), device z → world −x (toward the viewer)
  hp.three_dof.attractive = haptic::AttractiveParams{2.0, 500.0, 1e-4};
  hp.three_dof.k_vir_N_per_m = 40.0;
  hp.hfsc.enabled = hfsc;
  hp.hfsc.path_width_m = width;
  hp.hfsc.xhm.G_x = 1.75;  // §5.4.2: d_v = 3 m, k_sc = 25
  return hp;
}

// The flat-scatter operator (the negative control): σ_op fixed at what the model's operator has at its free
// speed without force, σ_free = b·v_free/(G_x·Z_ac) + σ0, and the same speed law: b and speed_factor are both
// scaled by ε (v_pref = speed_factor·G_x·φ/b unchanged), k_pw = 0, σ0 = σ_free — the speed term is then
// ε·b·v/(G_x·Z_ac), ~1e-9 m.
void make_scatter_flat(haptic::OperatorModelParams& op) {
  constexpr double kEps = 1e-6;
  const haptic::OperatorModel reference(op);
  const double v_free = reference.preferred_speed();
  const double sigma_free = op.xhm.b_s * v_free / (op.xhm.G_x * op.xhm.Z_ac) + op.xhm.sigma0_m;
  op.xhm.b_s *= kEps;
  op.speed_factor *= kEps;
  op.xhm.k_pw_s_per_N = 0.0;
  op.xhm.sigma0_m = sigma_free;
}

// One 3-minute-or-less experiment: bring the Falcon up (firmware, homing), then the operator drives
// the end-effector round the track for `seconds`. Rows of the cursor scatter go to `csv` (every 20 ms).
// `flat_scatter`: the negative control's operator (make_scatter_flat).
CaseResult run_case(const std::array<double, 3>& beta, bool hfsc, double width, std::uint64_t seed, double seconds,
                    double settle, const std::string& fw_dir, std::FILE* csv, const std::string& tag, bool flat_scatter) {
  CaseResult r;
  SimBoard board(default_sim_params(fw_dir, seed));
  board.power_on(0);
  hal::HapticDevice& dev = board.haptic();
  mocks::MockFalcon& falcon = board.falcon_mock();

  // Bring-up as the control task does it (ControlApp::service_haptic, then its output step): one
  // lifecycle step per tick, and a packet to the Falcon on EVERY tick the driver is Active — including
  // the tick activate() was called on. The Falcon is host-driven: it answers only the packets it
  // receives, and the driver reports silence for io.lost_timeout_s (2 ms) as a lost device. (The first
  // version of this loop wrote only from the tick after activation: the Falcon then heard nothing for
  // the 2 ms between the probe packet and the first read, was "lost", re-probed, and so on forever —
  // and, never sent a packet with the homing bit, never homed.)
  Nanoseconds now = 0;
  hal::HapticSample sample;
  const Nanoseconds bringup_limit = 10 * hal::kNsPerSec;
  const Nanoseconds homing_motion = 600 * hal::kNsPerMs;
  Nanoseconds active_since = -1;
  while (now < bringup_limit) {
    now += kTick;
    // Homing as in ibeam-blast: the grip out past the index marks and back over the first 600 ms.
    const double f = static_cast<double>(now) / static_cast<double>(homing_motion);
    (void)falcon.set_grip_position(Vec3(0.0, 0.0, f < 1.0 ? 0.04 * std::sin(kPi * f) : 0.0));
    board.step_devices(now);
    bool read_ok = false;
    switch (dev.state()) {
      case hal::HapticState::Unconfigured:
      case hal::HapticState::Configuring: (void)dev.configure(now); break;
      case hal::HapticState::Inactive: (void)dev.activate(now); break;
      case hal::HapticState::Fault: (void)dev.deactivate(now); break;
      case hal::HapticState::Active:
        if (active_since < 0) active_since = now;
        read_ok = dev.read(now, sample) == hal::HapticResult::Ok;
        break;
    }
    if (dev.state() == hal::HapticState::Active) (void)dev.write(now, hal::HapticCommand{});
    if (read_ok && sample.homed && now >= homing_motion) break;
  }
  if (!sample.homed || dev.state() != hal::HapticState::Active) {
    std::fprintf(stderr, "hfsc bring-up: state %s, homed mask %u, active since %lld ns, now %lld ns: %s\n",
                 hal::to_string(dev.state()), static_cast<unsigned>(falcon.homed_mask()),
                 static_cast<long long>(active_since), static_cast<long long>(now), dev.last_error());
    return r;
  }
  r.device_ok = true;

  haptic::HapticLoop loop(loop_params(hfsc, width));
  haptic::OperatorModelParams op;
  op.seed = seed;
  op.path.kind = haptic::TaskPathKind::CircularTrack;
  op.path.width_m = width;
  op.xhm.G_x = 1.75;
  if (flat_scatter) make_scatter_flat(op);
  haptic::OperatorModel operator_model(op);
  const Vec3 start = operator_model.path_point(0.0);
  loop.place_cursor(start);
  const Vec3 centre = op.path.centre_m;
  const Vec3 normal = operator_model.plane_normal();
  Vec3 p_e = start, v_e = Vec3::Zero();
  const Vec3 beta_c(beta[1] / (kLeverJ23 * kLeverJ23), beta[0] / (kLeverJ1 * kLeverJ1),
                    beta[1] / (kLeverJ23 * kLeverJ23));
  haptic::CircularTrackSigma sig(op.path.radius_m);
  std::uint64_t counted = 0, hfsc_ticks = 0;
  double force_sum = 0;
  const auto steps = static_cast<std::int64_t>(seconds / kDt);
  for (std::int64_t i = 0; i < steps; ++i) {
    now += kTick;
    haptic::OperatorInput oi;
    oi.felt_force_device = falcon.cartesian_force();
    oi.R_world_from_device = loop.mapper().rotation();
    oi.origin_world = loop.mapper().state().origin_world;
    oi.k_sc = loop.mapper().state().k_sc;
    const haptic::OperatorOutput oo = operator_model.step(oi, kDt);
    (void)falcon.set_grip_position(oo.grip_device);
    board.step_devices(now);
    if (dev.read(now, sample) != hal::HapticResult::Ok) {
      r.device_ok = false;
      break;
    }
    haptic::DeviceSample ds;
    ds.position = sample.position_m;
    haptic::RobotFeedback rf;
    rf.p_e1 = p_e;
    rf.p_e2 = p_e - Vec3(0.3, 0.0, 0.0);
    rf.v_e1 = v_e;
    const haptic::HapticLoopOutput ho = loop.step(ds, rf, kDt);
    hal::HapticCommand cmd;
    if (ho.status == Status::Ok) cmd.force_n = ho.wrench.force;
    (void)dev.write(now, cmd);
    // The damped joints 1–3 (see the file comment).
    v_e = ho.f_att[0].cwiseQuotient(beta_c);
    p_e += v_e * kDt;
    if (static_cast<double>(i) * kDt > settle) {  // after the start-up transient
      sig.add_point(p_e, centre, normal, v_e.norm(), width);
      ++counted;
      hfsc_ticks += ho.hfsc.active ? 1u : 0u;
      force_sum += ho.wrench.force.norm();
      if (csv != nullptr && i % 20 == 0) {
        const Vec3 d = p_e - centre;
        std::fprintf(csv, "%s,%lld,%.3f,%.3f,%.4f,%.4f,%.1f\n", tag.c_str(), static_cast<long long>(now),
                     d.dot(operator_model.params().path.axis_u) * 1e3, d.dot(operator_model.params().path.axis_v) * 1e3,
                     v_e.norm(), ho.wrench.force.norm(), op.path.radius_m * 1e3);
      }
    }
  }
  r.sigma_m = sig.sigma();
  r.speed = sig.mean_speed();
  r.ip = haptic::index_of_performance(r.speed, width, r.sigma_m);
  r.hfsc_fraction = counted ? static_cast<double>(hfsc_ticks) / static_cast<double>(counted) : 0.0;
  r.force_mean_N = counted ? force_sum / static_cast<double>(counted) : 0.0;
  return r;
}

}  // namespace

ScenarioSummary run_table_5_8_hfsc(const ScenarioOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "table-5-8-hfsc";
  const bool flat_scatter = negative_control(opt, sum) == "flat-scatter";
  std::filesystem::create_directories(opt.out_dir);
  sum.telemetry_csv = (std::filesystem::path(opt.out_dir) / "telemetry.csv").string();
  sum.summary_json = (std::filesystem::path(opt.out_dir) / "summary.json").string();
  std::FILE* csv = std::fopen(sum.telemetry_csv.c_str(), "w");
  if (csv == nullptr) throw std::runtime_error("table-5-8-hfsc: cannot write " + sum.telemetry_csv);
  std::fprintf(csv, "case,time_ns,cursor_u_mm,cursor_v_mm,ee_speed_mps,haptic_force_n,track_radius_mm\n");

  const int seeds = opt.quick ? 1 : 5;
  // The thesis's test period is one minute; quick: 12 s (10 s measured) to keep the CI subset short.
  const double seconds = opt.quick ? 12.0 : 60.0;
  const double settle = opt.quick ? 2.0 : 5.0;
  // mean over seeds: [level][width][hfsc]
  double sigma[3][4][2] = {}, ip[3][4][2] = {}, speed[3][4][2] = {}, active[3][4][2] = {}, force[3][4][2] = {};
  for (std::size_t b = 0; b < 3; ++b)
    for (std::size_t w = 0; w < 4; ++w)
      for (int h = 0; h < 2; ++h)
        for (int s = 0; s < seeds; ++s) {
          const std::uint64_t seed = opt.seed + static_cast<std::uint64_t>(s);
          char tag[64];
          std::snprintf(tag, sizeof tag, "b%zu-w%.0f-%s-s%llu", b + 1, kWidths[w] * 1e3, h ? "hfsc" : "off",
                        static_cast<unsigned long long>(seed));
          // Only the β2, φ = 40 mm cases go to the scatter CSV in full (Fig. 5.34 style); the rest are
          // summarised, to keep the file small.
          std::FILE* rows = (b == 1 && w == 1 && s == 0) ? csv : nullptr;
          const CaseResult r =
              run_case(kBeta[b], h == 1, kWidths[w], seed, seconds, settle, sim_firmware_dir(), rows, tag, flat_scatter);
          if (!r.device_ok) sum.failures.push_back(std::string(tag) + ": the mock Falcon did not come up / was lost");
          sum.ticks += static_cast<std::uint64_t>(seconds * 1000);
          sum.simulated_s += seconds;
          sigma[b][w][h] += r.sigma_m / seeds;
          ip[b][w][h] += r.ip / seeds;
          speed[b][w][h] += r.speed / seeds;
          active[b][w][h] += r.hfsc_fraction / seeds;
          force[b][w][h] += r.force_mean_N / seeds;
        }
  if (std::fclose(csv) != 0) sum.failures.push_back("telemetry.csv could not be written");

  sum.tick_s = kDt;
  sum.runs = static_cast<std::uint32_t>(3 * 4 * 2 * seeds);
  int improved = 0;
  for (std::size_t b = 0; b < 3; ++b)
    for (std::size_t w = 0; w < 4; ++w) {
      const double ratio = sigma[b][w][1] / sigma[b][w][0];
      // The table in summary.json (results files are made from it): σ (mm), IP (1/s), mean speed (m/s), without / with.
      const auto figure = [&](const char* what, double value) {
        char key[64];
        std::snprintf(key, sizeof key, "%s_beta%zu_phi%.0f", what, b + 1, kWidths[w] * 1e3);
        sum.figures.emplace_back(key, value);
      };
      figure("sigma_off_mm", sigma[b][w][0] * 1e3);
      figure("sigma_on_mm", sigma[b][w][1] * 1e3);
      figure("sigma_ratio", ratio);
      figure("ip_off", ip[b][w][0]);
      figure("ip_on", ip[b][w][1]);
      figure("speed_off_mps", speed[b][w][0]);
      figure("speed_on_mps", speed[b][w][1]);
      figure("hfsc_active", active[b][w][1]);
      figure("thesis_sigma_off_mm", kThesisSigmaOff[b][w]);  // Table 5.8, quoted beside ours
      figure("thesis_sigma_on_mm", kThesisSigmaOn[b][w]);
      if (ratio <= kImprovement) {
        ++improved;
        continue;
      }
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "beta%zu phi %.0f mm: sigma with HFSC %.2f mm not 10 %% below without %.2f mm (ratio %.3f, needed <= %.2f)",
                    b + 1, kWidths[w] * 1e3, sigma[b][w][1] * 1e3, sigma[b][w][0] * 1e3, ratio, kImprovement);
      sum.failures.push_back(buf);
    }
  sum.figures.emplace_back("cells_improved_of_12", improved);

  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# table-5-8-hfsc — HFSC on the circular track (thesis §5.4.2, Tables 5.7 and 5.8)\n\n"
                 "r_b = 375 mm, k_sc = 25, G_x = 1.75; simulated operator on the mock Falcon through the real driver; "
                 "virtual robot = damped joints 1–3 (β1/β2/β3). %d seed(s) × %.0f s per case, σ and IP from %.0f s on; "
                 "means over the seeds. Thesis: one participant, 5 repeats × 1 min.\n\n"
                 "## σ of r_a (mm) — ours vs Table 5.8\n\n"
                 "| level | φ (mm) | ours without | ours with | thesis without | thesis with | HFSC active |\n"
                 "|---|---|---|---|---|---|---|\n",
                 seeds, seconds, settle);
    for (std::size_t b = 0; b < 3; ++b)
      for (std::size_t w = 0; w < 4; ++w)
        std::fprintf(md, "| β%zu | %.0f | %.2f | %.2f | %.1f | %.1f | %.0f %% |\n", b + 1, kWidths[w] * 1e3,
                     sigma[b][w][0] * 1e3, sigma[b][w][1] * 1e3, kThesisSigmaOff[b][w], kThesisSigmaOn[b][w],
                     active[b][w][1] * 100);
    std::fprintf(md,
                 "\n## Index of performance IP (5.4) — ours vs Table 5.7 (averages)\n\n"
                 "| level | φ (mm) | ours without | ours with | thesis without | thesis with | mean speed without / with "
                 "(m/s) | mean |F| without / with (N) |\n|---|---|---|---|---|---|---|---|\n");
    for (std::size_t b = 0; b < 3; ++b)
      for (std::size_t w = 0; w < 4; ++w)
        std::fprintf(md, "| β%zu | %.0f | %.1f | %.1f | %.1f | %.1f | %.3f / %.3f | %.2f / %.2f |\n", b + 1,
                     kWidths[w] * 1e3, ip[b][w][0], ip[b][w][1], kThesisIpOff[b][w], kThesisIpOn[b][w],
                     speed[b][w][0], speed[b][w][1], force[b][w][0], force[b][w][1]);
    std::fprintf(md,
                 "\nPass: σ with HFSC at least 10 %% below σ without (ratio ≤ 0.9) at β1, β2 and β3 for every width. "
                 "Result: **%s**%s.\n\n"
                 "What the simulated operator builds in: its scatter grows with its speed (the steering law (5.22) "
                 "solved for σ, plus (5.19)), any force against its motion slows it, and the plant is a first-order "
                 "stand-in for the damped joints — so HFSC lowering σ here largely follows from the model; the "
                 "negative control `flat-scatter` (scatter independent of speed) must not reach the criterion.\n\n"
                 "Plots (β2, φ = 40 mm, first seed): cursor_scatter.png (Fig. 5.34 right: r_a round the track), "
                 "force_speed.png (Fig. 5.34 left: haptic force vs end-effector speed), ee_speed.png.\n",
                 sum.failures.empty() ? "PASSED" : "FAILED",
                 flat_scatter ? " (negative control flat-scatter: the operator's scatter does not fall with speed)" : "");
  }
  for (std::size_t b = 0; b < 3; ++b) {
    std::printf("  beta%zu sigma mm (off/on):", b + 1);
    for (std::size_t w = 0; w < 4; ++w) std::printf("  %.0f: %.2f/%.2f", kWidths[w] * 1e3, sigma[b][w][0] * 1e3, sigma[b][w][1] * 1e3);
    std::printf("\n");
  }
  sum.final_state = "n/a (haptic loop only)";
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
