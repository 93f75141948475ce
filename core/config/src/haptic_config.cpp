#include "vf2/config/haptic_config.hpp"

#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string>

namespace vf2::config {

namespace {
constexpr double kMm = kMmToM;
constexpr double kDeg = kDegToRad;
constexpr double kKgf = kKgfToN;

Range positive(double max) { return Range{0.0, max, true, false}; }
Range non_negative(double max) { return Range{0.0, max, false, false}; }

// The XHM/steering-law keys shared by [hfsc] (the controller's model of the operator) and
// [operator_model] (the simulated person, which may differ).
haptic::XhmParams read_xhm(Section& s) {
  haptic::XhmParams x;
  x.k_pw_s_per_N = s.number({"k_pw_m_per_kgf_mps", "m/(kgf·m/s)",
                             "XHM power-expense coefficient: σ = k_pw·F_h·v_a + σ0 (5.19); 2.3/(2π·0.3) mm with "
                             "(5.17)'s 2.3 per rev/s as Table 5.4 fits it (the thesis prints 0.00767 in (5.20), "
                             "reading ω in rad/s: 2π times larger)"},
                            haptic::kDefaultKPw, non_negative(1.0)) / kKgf;
  x.sigma0_m = s.number({"sigma0_mm", "mm", "XHM σ0 (5.19); thesis 0.5675 (5.17)"}, 0.5675, non_negative(100.0)) * kMm;
  x.b_s = s.number({"steering_b_s", "s", "steering-law speed coefficient b (B.1); thesis 0.1958 (B.2)"}, 0.1958,
                   positive(100.0));
  x.a_s = s.number({"steering_a_s", "s", "steering-law start/stop time a (B.1); thesis 0.4453 (B.2)"}, 0.4453,
                   non_negative(100.0));
  x.G_x = s.number({"G_x", "", "control scale (5.11): k_sc·∅_scn/(2 d_v tan(α_v/2) + ∅_scn); thesis 1.75 (§5.4.2)"},
                   1.75, positive(1000.0));
  x.Z_ac = s.number({"Z_ac", "", "accuracy coefficient: the path must hold Z_ac·σ (4 → 95.4 %)"}, 4.0, positive(10.0));
  return x;
}
// The grip buttons' roles: numbers from 1, each within the configured device's buttons (the Falcon's
// grip has 4, the stylus 8: the drivers' button_count), no two roles on one button.
void read_buttons(Section& s, HapticConfig& c) {
  const int count = c.device == haptic::DeviceKind::ThreeDof ? 4 : 8;
  const char* device = c.device == haptic::DeviceKind::ThreeDof       ? "\"falcon\""
                       : c.device == haptic::DeviceKind::SixDofForce3 ? "\"six_dof_force3\""
                                                                      : "\"six_dof_force6\"";
  struct Role {
    const char* key;
    const char* what;
    int def;
    int* out;
  };
  const Role roles[] = {
      {"deadman_button", "grip button (from 1) of the dead-man: held = enable", 1, &c.deadman_button},
      {"orientation_button", "grip button (from 1) held for orientation mode: the spot locked, the cursor turns "
                             "the nozzle (4.8)-(4.10)", 2, &c.orientation_button},
      {"stream_button", "grip button (from 1) held for stream-length mode: the cursor along the stream sets J7", 3,
       &c.stream_button},
  };
  for (const Role& r : roles) {
    const std::int64_t b = s.integer({r.key, "", r.what}, r.def, Range{1, 8});
    *r.out = static_cast<int>(b);
    if (b > count) {
      s.error(r.key, "button " + std::to_string(b) + " does not exist: haptic.device = " + std::string(device) + " has buttons 1.." +
                         std::to_string(count),
              std::to_string(b));
      *r.out = r.def;
    }
  }
  // Two roles on one button: the error names the later key written in the file (else the earlier one).
  for (std::size_t i = 0; i < std::size(roles); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      if (*roles[i].out != *roles[j].out) continue;
      const Role& at = s.has(roles[i].key) ? roles[i] : roles[j];
      const Role& other = &at == &roles[i] ? roles[j] : roles[i];
      s.error(at.key, "button " + std::to_string(*at.out) + " is also haptic." + other.key +
                          ": each role needs its own button",
              std::to_string(*at.out));
    }
}
}  // namespace

HapticConfig read_haptic(Section& s) { return read_haptic(s, field::AttractiveParams{}); }

HapticConfig read_haptic(Section& s, const field::AttractiveParams& attractive) {
  HapticConfig c;
  const std::size_t dev = s.choice({"device", "", "falcon (3-DOF position and force), six_dof_force3 (Phantom "
                                                  "Omni: 6-DOF position, 3-DOF force), six_dof_force6"},
                                   {"falcon", "six_dof_force3", "six_dof_force6"}, std::size_t{0});
  c.device = dev == 1 ? haptic::DeviceKind::SixDofForce3
             : dev == 2 ? haptic::DeviceKind::SixDofForce6
                        : haptic::DeviceKind::ThreeDof;
  const double k_vir = s.number({"k_vir_N_per_m", "N/m", "virtual spring F_h = k_vir (p_e − p_a), world metres (4.5)"},
                                40.0, positive(1e5));
  // (4.7) is (3.28): one parameter set, [vf2]'s. These keys were a second set (20 N, 400 /m) that drove nothing
  // in the runtime (the controller applies (3.28) with [vf2]'s gains to the haptic loop's targets).
  const std::string one_set = "(4.7) is (3.28), one parameter set for the controller and the haptic loop; write ";
  s.retired("k_att_N", one_set + "vf2.k_att1_n (K_att, N; default 5) instead");
  s.retired("k_s_per_m", one_set + "vf2.k_s_per_m (K_s, 1/m; default 200) instead");
  s.retired("eps0", one_set + "vf2.epsilon0 (ε0; default 0.0001) instead");
  haptic::AttractiveParams att;
  att.k_att_N = attractive.k_att1;
  att.k_s_per_m = attractive.k_s;
  att.eps0 = attractive.epsilon0;
  c.three_dof.attractive = att;
  c.three_dof.k_vir_N_per_m = k_vir;
  c.three_dof.offset_decay_s = s.number({"mode_switch_decay_s", "s", "after a grip-button switch the cursor is "
                                                                    "re-seated; the offset decays with this time "
                                                                    "constant (0 = at once)"},
                                        0.5, non_negative(60.0));
  c.six_dof.attractive = att;
  c.six_dof.k_vir_N_per_m = k_vir;
  c.six_dof.k_torsion_Nm_per_rad = s.number({"k_torsion_Nm_per_rad", "N·m/rad", "torsion spring σ_h (4.16)"}, 0.2,
                                            non_negative(100.0));
  c.six_dof.stream_length_m = s.number({"stream_length_mm", "mm", "l_s: required stream length (4.17)"}, 300.0,
                                       Range{100.0, 500.0}) * kMm;
  const Vec3 cap = s.vec3({"capacity_kgf", "kgf", "per-axis device force capacity X, Y, Z (Fig. 5.10)"},
                          Vec3{0.7, 0.7, 1.8}, Range{0.0, 10.0, true, false});
  c.limits.capacity_N = cap * kKgf;
  c.limits.soft_knee = s.number({"soft_knee", "", "fraction of capacity where the soft limit starts bending"}, 0.8,
                                Range{0.1, 0.99});
  c.limits.max_rate_N_per_s = s.number({"max_force_rate_N_per_s", "N/s", "force-rate limit ‖Δf‖/dt"}, 300.0,
                                       positive(1e6));
  c.limits.max_device_speed_m_per_s = s.number({"max_device_speed_m_per_s", "m/s", "fastest physical grip motion; "
                                                                                 "a faster step is a fault; also bounds "
                                                                                 "the hand speed of (4.27)/(4.28)"},
                                               3.0, positive(100.0));
  c.limits.jump_allowance_m = s.number({"jump_allowance_mm", "mm", "per-tick allowance on top of the speed bound "
                                                                 "(encoder quantisation, jitter)"},
                                       2.0, non_negative(100.0)) * kMm;
  c.period_s = s.number({"period_s", "s", "haptic loop period T (about 1 kHz needed, §2.4.3)"}, 1e-3,
                        Range{0.0, 0.1, true, false});
  c.device_damping_Ns_per_m = s.number({"device_damping_Ns_per_m", "N·s/m", "physical damping b of the device for "
                                                                          "the passivity bound b > K·T/2"},
                                       1.0, non_negative(1e4));
  read_buttons(s, c);
  s.finish();
  return c;
}

WorkspaceConfig read_workspace(Section& s) {
  WorkspaceConfig c;
  haptic::WorkspaceParams& p = c.params;
  p.yaw_rad = s.number({"camera_yaw_deg", "deg", "observer camera about z (4.22)"}, 0.0, Range{-360, 360}) * kDeg;
  p.pitch_rad = s.number({"camera_pitch_deg", "deg", "observer camera about x (4.22)"}, 0.0, Range{-360, 360}) * kDeg;
  p.roll_rad = s.number({"camera_roll_deg", "deg", "observer camera about y (4.22)"}, 0.0, Range{-360, 360}) * kDeg;
  p.initial_origin_m = s.vec3({"origin_mm", "mm", "0_p_h at start, world frame (4.25)"}, Vec3::Zero(),
                              Range{-1e6, 1e6}) * kMm;
  p.k_sc_min = s.number({"k_sc_min", "", "smallest workspace scale (thesis tests 11.1)"}, 11.1, positive(1e4));
  p.k_sc_max = s.number({"k_sc_max", "", "largest workspace scale (thesis tests 43.5)"}, 43.5, positive(1e4));
  p.k_sc_initial = s.number({"k_sc_initial", "", "workspace scale at start (recommended 25, §5.2.4)"}, 25.0,
                            positive(1e4));
  if (p.k_sc_min > p.k_sc_max)
    s.error("k_sc_min", "must not exceed k_sc_max (" + format_number(p.k_sc_max) + ")", format_number(p.k_sc_min));
  else if (p.k_sc_initial < p.k_sc_min || p.k_sc_initial > p.k_sc_max)
    s.error("k_sc_initial", "must lie in [k_sc_min, k_sc_max] = [" + format_number(p.k_sc_min) + ", " +
                                format_number(p.k_sc_max) + "]",
            format_number(p.k_sc_initial));
  p.k_sp_per_m = s.number({"k_sp_per_m", "1/m", "expansion coefficient k_sp > 0: dk_sc/dt = k_sp·‖h_v_a‖ (4.27)"},
                          200.0, positive(1e6));
  p.k_sn_per_s = s.number({"k_sn_per_s", "1/s", "contraction rate k_sn < 0 below v_ht (4.27)"}, -20.0,
                          Range{-1e6, 0.0, false, true});
  p.v_ht_m_per_s = s.number({"v_ht_mm_s", "mm/s", "hand-speed threshold v_ht (4.27, 4.28)"}, 50.0, positive(1e4)) * kMm;
  p.v_hysteresis_m_per_s = s.number({"v_hysteresis_mm_s", "mm/s", "± band around v_ht against chatter"}, 5.0,
                                    non_negative(1e4)) * kMm;
  if (p.v_hysteresis_m_per_s >= p.v_ht_m_per_s)
    s.error("v_hysteresis_mm_s", "must be smaller than v_ht_mm_s (" + format_number(p.v_ht_m_per_s / kMm) + ")",
            format_number(p.v_hysteresis_m_per_s / kMm));
  p.k_dp = s.number({"k_dp", "", "drifting rate k_dp ≥ 0: d0_p_h/dt = k_dp·0_v_a when fast (4.28)"}, 0.5,
                    non_negative(10.0));
  p.k_em_m_per_s = s.number({"k_em_mm_s", "mm/s", "edge-motion speed of the origin (4.29)"}, 100.0,
                            non_negative(1e4)) * kMm;
  p.edge_fraction = s.number({"edge_fraction", "", "edge motion beyond this fraction of the device workspace "
                                                   "(0.9 in (4.29))"},
                             0.9, Range{0.0, 1.0, true, true});
  p.workspace_radius_m = s.number({"workspace_radius_mm", "mm", "‖h_p_a,max‖: Falcon ≈ 100 mm cube → 50"}, 50.0,
                                  positive(1000.0)) * kMm;
  p.filter_cutoff_hz = s.number({"speed_filter_cutoff_hz", "Hz", "first-order low-pass of the cursor speed; "
                                                                "delay 1/(2π f_c)"},
                                15.0, positive(500.0));
  p.scaling_enabled = s.boolean({"scaling", "", "scaling control (4.27)"}, true);
  p.drifting_enabled = s.boolean({"drifting", "", "drifting control (4.28)"}, true);
  p.edge_motion_enabled = s.boolean({"edge_motion", "", "edge-motion control (4.29)"}, true);
  s.finish();
  return c;
}

HfscConfig read_hfsc(Section& s) {
  HfscConfig c;
  haptic::HfscParams& p = c.params;
  p.enabled = s.boolean({"enabled", "", "Haptic Force-Speed Control (§5.4)"}, true);
  p.k_hf_N_per_mps = s.number({"k_hf_N_per_mps", "N/(m/s)", "gain on the hand-speed excess G_h(‖ṗ_e‖ − v_a)"},
                              1500.0, non_negative(1e7));
  p.path_width_m = s.number({"path_width_mm", "mm", "φ of the task (§5.4.2: 20–80)"}, 40.0, positive(1e4)) * kMm;
  p.xhm = read_xhm(s);
  p.max_force_N = s.number({"max_force_kgf", "kgf", "largest HFSC force before the device limits"}, 0.5,
                           non_negative(10.0)) * kKgf;
  if (!(p.path_width_m > p.xhm.Z_ac * p.xhm.sigma0_m))
    s.error("path_width_mm", "the path is narrower than Z_ac·σ0 = " + format_number(p.xhm.Z_ac * p.xhm.sigma0_m / kMm) +
                                 " mm: (5.23) gives no speed at all",
            format_number(p.path_width_m / kMm));
  s.finish();
  return c;
}

OperatorModelConfig read_operator_model(Section& s) {
  OperatorModelConfig c;
  haptic::OperatorModelParams& p = c.params;
  const std::size_t errors_before = s.diagnostics().errors.size();
  p.seed = static_cast<std::uint64_t>(
      s.integer({"seed", "", "random seed: same seed and inputs → the same run"}, 1, Range{0, 9.0e15}));
  const std::size_t kind = s.choice({"path", "", "task path: circle (§5.4.2), raster (I-beam, Fig. 3.27) or "
                                                 "point_to_point"},
                                    {"circle", "raster", "point_to_point"}, std::size_t{0});
  p.path.kind = kind == 1 ? haptic::TaskPathKind::IBeamRaster
                : kind == 2 ? haptic::TaskPathKind::PointToPoint
                            : haptic::TaskPathKind::CircularTrack;
  p.path.centre_m = s.vec3({"centre_mm", "mm", "circle centre, or the raster/waypoint origin, world"},
                           Vec3{1200.0, 0.0, 600.0}, Range{-1e6, 1e6}) * kMm;
  p.path.axis_u = s.vec3({"axis_u", "", "first in-plane axis of the wall"}, Vec3{0, 1, 0}, Range{-1, 1});
  p.path.axis_v = s.vec3({"axis_v", "", "second in-plane axis of the wall"}, Vec3{0, 0, 1}, Range{-1, 1});
  p.path.radius_m = s.number({"radius_mm", "mm", "circular track radius r_b (375 in §5.4.2)"}, 375.0,
                             positive(1e4)) * kMm;
  p.path.width_m = s.number({"width_mm", "mm", "track width φ (20–80 in §5.4.2)"}, 40.0, positive(1e4)) * kMm;
  p.path.clockwise = s.boolean({"clockwise", "", "direction round the circle (§5.4.2: clockwise)"}, true);
  p.path.raster_width_m = s.number({"raster_width_mm", "mm", "raster pass length"}, 600.0, positive(1e5)) * kMm;
  p.path.raster_height_m = s.number({"raster_height_mm", "mm", "raster height"}, 300.0, non_negative(1e5)) * kMm;
  p.path.raster_pitch_m = s.number({"raster_pitch_mm", "mm", "raster pass spacing"}, 50.0, positive(1e5)) * kMm;
  p.path.waypoint_count = s.tables(
      {"waypoints", "", "point-to-point waypoints in the wall plane"}, haptic::kMaxPathVertices,
      [&](Section& w, std::size_t i) {
        const double u = w.number({"u_mm", "mm", "along axis_u"}, std::nullopt, Range{-1e5, 1e5}) * kMm;
        const double v = w.number({"v_mm", "mm", "along axis_v"}, std::nullopt, Range{-1e5, 1e5}) * kMm;
        w.finish();
        if (i < p.path.waypoints_uv.size()) p.path.waypoints_uv[i] = Vec3{u, v, 0.0};
      },
      false);
  p.path.dwell_s = s.number({"dwell_s", "s", "pause at each waypoint"}, 0.5, non_negative(60.0));
  p.xhm = read_xhm(s);
  p.speed_factor = s.number({"speed_factor", "", "operator speed as a multiple of the steering-law speed G_x·φ/b"},
                            2.0, positive(10.0));
  p.push_force_N = s.number({"push_force_N", "N", "opposing force that halves the operator's speed"}, 3.0,
                            positive(100.0));
  p.max_speed_m_per_s = s.number({"max_speed_m_s", "m/s", "task-space speed cap"}, 1.0, positive(10.0));
  p.scatter_correlation_s = s.number({"scatter_correlation_s", "s", "correlation time of the positional scatter"},
                                     0.4, positive(10.0));
  p.scatter_smoothing_s = s.number(
      {"scatter_smoothing_s", "s", "lag of the positional scatter (hand bandwidth); 0 = bare Ornstein-Uhlenbeck"},
      0.05, non_negative(10.0));
  p.start_delay_s = s.number({"start_delay_s", "s", "hold still this long at the start"}, 0.5, non_negative(60.0));
  // The path itself must be usable (axes, radius, waypoints, raster size).
  if (s.diagnostics().errors.size() == errors_before) {
    haptic::OperatorModel probe;
    if (probe.configure(p) != Status::Ok) {
      const char* key = p.path.kind == haptic::TaskPathKind::PointToPoint ? "waypoints"
                        : p.path.kind == haptic::TaskPathKind::IBeamRaster ? "raster_pitch_mm"
                                                                           : "axis_u";
      const std::string why =
          p.path.kind == haptic::TaskPathKind::PointToPoint
              ? "point_to_point needs 2 to " + std::to_string(haptic::kMaxPathVertices) + " waypoints of non-zero total length"
          : p.path.kind == haptic::TaskPathKind::IBeamRaster
              ? "the raster needs at most " + std::to_string(haptic::kMaxPathVertices / 2) +
                    " passes (raster_height_mm / raster_pitch_mm + 1) and two independent axes"
              : "axis_u and axis_v must be non-zero and not parallel";
      s.error(key, why);
    }
  }
  s.finish();
  return c;
}

haptic::PassivityCheck check_haptic_passivity(const HapticConfig& h, const WorkspaceConfig& w, Diagnostics& d,
                                              const std::string& file) {
  const double k_hand = h.three_dof.k_vir_N_per_m * w.params.k_sc_max;
  const haptic::PassivityCheck c = haptic::check_passivity(k_hand, h.device_damping_Ns_per_m, h.period_s);
  if (!c.passive) {
    Diagnostic diag;
    diag.file = file;
    diag.key = "haptic.k_vir_N_per_m";
    diag.value = format_number(h.three_dof.k_vir_N_per_m);
    diag.message = "stiffness at the hand k_vir·k_sc_max = " + format_number(k_hand) +
                   " N/m exceeds the passivity bound 2b/T = " + format_number(c.max_stiffness_N_per_m) +
                   " N/m (b = device_damping_Ns_per_m, T = period_s): the device may buzz or go unstable";
    d.warnings.push_back(diag);
  }
  return c;
}

}  // namespace vf2::config
