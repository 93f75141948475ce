#include "vf2/hil/scenario.hpp"
#include "vf2/hil/oscillation.hpp"
#include "vf2/version.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <utility>

namespace vf2::hil {

// The scenarios, one line each. (An explicit list: self-registering objects in a static library are
// dropped by the linker when nothing else references them.)
ScenarioSummary run_ibeam_blast(const ScenarioOptions& opt);
ScenarioSummary run_table_4_1(const ScenarioOptions& opt);
ScenarioSummary run_fig_3_24_hole(const ScenarioOptions& opt);
ScenarioSummary run_fig_3_27_speed(const ScenarioOptions& opt);
ScenarioSummary run_fig_3_28_orientation(const ScenarioOptions& opt);
ScenarioSummary run_fig_4_15_kf(const ScenarioOptions& opt);
ScenarioSummary run_table_5_8_hfsc(const ScenarioOptions& opt);
ScenarioSummary run_field_channel(const ScenarioOptions& opt);
ScenarioSummary run_fig_4_12_mapping(const ScenarioOptions& opt);
ScenarioSummary run_orientation_mode(const ScenarioOptions& opt);
ScenarioSummary run_stream_length(const ScenarioOptions& opt);
ScenarioSummary run_six_dof(const ScenarioOptions& opt);
ScenarioSummary run_restricted_panel(const ScenarioOptions& opt);
ScenarioSummary run_coverage_raster(const ScenarioOptions& opt);

const std::vector<ScenarioInfo>& scenarios() {
  static const std::vector<ScenarioInfo> list = {
      {"ibeam-blast",
       "the main job: home, arm, teleop blasting of the I-beam web, e-stop press and reset, PathFollow raster",
       run_ibeam_blast,
       {{"stop-too-long", "the controller's category-1 stop lasts 1.5 s and never sees the arm at rest; bounds from the 1 s specification",
         "e-stop: drive enable off"}}},
      {"table-4-1",
       "thesis Table 4.1 / 4.5.3: link cycle and time delay, open and closed loop, 25 and 50 %, 115200 and 38400 baud",
       run_table_4_1,
       {{"slow-robot-controller", "the mock robot controller answers in 3 x 2.7 ms while the link expects 2.7 ms",
         "not within 10 %"}}},
      {"restricted-panel",
       "issue 20: the operator blasts the web beside a plywood panel, then aims at it; 0 ticks with the valve open within the restricted clearance (on the wires)",
       run_restricted_panel},
      {"coverage-raster",
       "issue 20: PathFollow blasts a selected web region on a raster spaced from the spot's footprint; >= 95 % covered (on the wires)",
       run_coverage_raster,
       {{"spacing-wider", "rows 3 footprint radii apart (overlap -0.5): strips between the rows are never in the footprint",
         "below 95 %"},
        {"valve-gated", "the valve output never opens (blast_valve_allowed = false)", "below 95 %"}}},
      {"field-channel",
       "thesis 4.5.4: teleop raster at the channel's top corner, into the steel; haptic force range, mean EE speed; no intrusion/overrun",
       run_field_channel,
       {{"no-environment-field",
         "K_f = 0 (the environment's repulsive field off), the same operator, whose raster reaches into the deck and top flange",
         "inside D_min"}}},
      {"fig-3-24-hole",
       "thesis 3.7.2.1 / Fig. 3.24: through the hole of a plate to targets 2-4; within 30 mm, beyond the plate, no intrusion",
       run_fig_3_24_hole,
       {{"targets-behind-plate", "targets 2-4 moved 450 mm sideways, behind the plate's solid part", "target 2: the blast stream crosses the plate"}}},
      {"fig-3-27-speed",
       "thesis 3.7.2.2 / Fig. 3.27: PathFollow raster on the I-beam at 15/35/75 mm/s; speed error grows with speed",
       run_fig_3_27_speed,
       {{"speed-lowered", "the runs at 75, 35, 15 mm/s: the speed falls while the criterion expects it to rise",
         "the speed error did not grow"}}},
      {"fig-3-28-orientation",
       "thesis 3.7.2.3 / Fig. 3.28: 500 mm line at 15/35/75/115 mm/s; orientation error grows with speed",
       run_fig_3_28_orientation,
       {{"speed-lowered", "the runs at 115, 75, 35, 15 mm/s: the speed falls while the criterion expects the error to grow with it",
         "the orientation error did not grow"}}},
      {"fig-4-15-kf",
       "thesis 4.3 / Fig. 4.15: cursor pulled behind a wall; K_f of (4.36) holds, a violating K_f breaks through",
       run_fig_4_15_kf},
      {"table-5-8-hfsc",
       "thesis Tables 5.7/5.8 (5.4.2): circular track, 4 widths x 3 damping levels, with/without HFSC; sigma and IP",
       run_table_5_8_hfsc,
       {{"flat-scatter", "an operator whose scatter does not fall with speed (same speed law)", "not 10 % below"}}},
      {"fig-4-12-mapping",
       "thesis Fig. 4.12/4.13 (4.3): rectangle on the I-beam web, workspace enlarging, drifting, back to its size",
       run_fig_4_12_mapping,
       {{"k_sn-too-small", "the controller contracts at k_sn / 10 (-2 /s) while the criterion keeps -20 /s",
         "not at k_sn"}}},
      {"orientation-mode",
       "thesis 4.2.1 / Fig. 4.6: button 2 held, the grip tilts the nozzle >= 30 deg about the locked spot; no jump at press/release",
       run_orientation_mode},
      {"stream-length",
       "teleop: button 3 held, the grip along the stream sets J7 from 200 to 400 mm with the spot held; then held",
       run_stream_length},
      {"six-dof",
       "thesis 4.2.2 / Fig. 4.8: a 6-DOF stylus (mock, documented protocol) turned 35 deg about its tip; the nozzle follows >= 30 deg",
       run_six_dof},
  };
  return list;
}

const ScenarioInfo* find_scenario(const std::string& name) {
  for (const auto& s : scenarios())
    if (s.name == name) return &s;
  return nullptr;
}

namespace {
std::string escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}
}  // namespace

bool write_summary_json(const ScenarioSummary& s, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  // null, never 0.0, when no obstacle point was ever in range of a field (min_clearance_status says so).
  char num[32];
  std::snprintf(num, sizeof num, "%.6f", s.min_clearance_m);
  const std::string clearance = s.clearance_measured ? std::string(num) : std::string("null");
  // The build first, as the site's summary.json has it: which vf2 produced this run.
  const BuildInfo& build = build_info();
  std::fprintf(f, "{\n  \"vf2_version\": \"%s\",\n  \"commit\": \"%s\",\n  \"build_type\": \"%s\",\n  \"board\": \"sim\",",
               escape(build.version).c_str(), escape(build.commit).c_str(), escape(build.build_type).c_str());
  std::fprintf(f, "\n  \"scenario\": \"%s\",\n  \"passed\": %s,\n  \"failures\": [", escape(s.name).c_str(),
               s.passed ? "true" : "false");
  for (std::size_t i = 0; i < s.failures.size(); ++i) std::fprintf(f, "%s\"%s\"", i ? ", " : "", escape(s.failures[i]).c_str());
  // The controller's figures are null when no control task ran (table-4-1, table-5-8-hfsc): not measured, not 0.
  const bool c = s.control_task_ran;
  const auto fixed = [](bool measured, const char* fmt, double v) {
    if (!measured) return std::string("null");
    char b[40];
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  const auto count = [](bool measured, std::uint64_t v) { return measured ? std::to_string(v) : std::string("null"); };
  char hash[24] = "null";
  if (s.telemetry_hashed) std::snprintf(hash, sizeof hash, "\"%016" PRIx64 "\"", s.telemetry_hash);
  const bool force_measured = c && s.haptic_force_max_n > 0.0;
  const bool step_measured = c && s.step_max_us > 0.0;
  std::fprintf(f,
               "],\n  \"ticks\": %" PRIu64 ",\n  \"tick_s\": %.6f,\n  \"runs\": %u,\n  \"simulated_s\": %.3f,\n  \"wall_s\": %.3f"
               ",\n  \"overruns\": %" PRIu64 ",\n  \"min_clearance_m\": %s,\n  \"intrusions\": %" PRIu64
               ",\n  \"haptic_force_min_n\": %s,\n  \"haptic_force_max_n\": %s,\n  \"estop_presses\": %s"
               ",\n  \"estop_reaction_ticks\": %s,\n  \"estop_press_to_gate_ticks\": %s"
               ",\n  \"step_p50_us\": %s,\n  \"step_p99_us\": %s,\n  \"step_max_us\": %s,\n  \"mean_ee_speed_mps\": %s"
               ",\n  \"blast_s\": %s,\n  \"path_completed_m\": %s,\n  \"path_length_m\": %s"
               ",\n  \"telemetry_records\": %" PRIu64 ",\n  \"telemetry_dropped\": %" PRIu64
               ",\n  \"telemetry_hash\": %s,\n  \"final_state\": \"%s\",\n  \"telemetry_csv\": \"%s\"",
               s.ticks, s.tick_s, s.runs, s.simulated_s, s.wall_s, s.overruns, clearance.c_str(), s.intrusions,
               fixed(force_measured, "%.4f", s.haptic_force_min_n).c_str(),
               fixed(force_measured, "%.4f", s.haptic_force_max_n).c_str(), count(c, s.estop_presses).c_str(),
               count(c, s.estop_reaction_ticks).c_str(), count(c, s.estop_press_to_gate_ticks).c_str(),
               fixed(step_measured, "%.2f", s.step_p50_us).c_str(), fixed(step_measured, "%.2f", s.step_p99_us).c_str(),
               fixed(step_measured, "%.2f", s.step_max_us).c_str(), fixed(c, "%.4f", s.mean_ee_speed_mps).c_str(),
               fixed(c, "%.3f", s.blast_s).c_str(), fixed(c, "%.4f", s.path_completed_m).c_str(),
               fixed(c, "%.4f", s.path_length_m).c_str(), s.telemetry_records, s.telemetry_dropped, hash,
               escape(s.final_state).c_str(), escape(s.telemetry_csv).c_str());
  std::fprintf(f, ",\n  \"min_clearance_status\": \"%s\"", s.clearance_measured ? "measured" : "no obstacle in range");
  // A negative control's run (ScenarioInfo::negative_controls): its criteria were meant to fail.
  if (s.negative_control.empty()) std::fprintf(f, ",\n  \"negative_control\": null");
  else std::fprintf(f, ",\n  \"negative_control\": \"%s\"", escape(s.negative_control).c_str());
  // Clearance per pair: null where nothing was in range (no pair configured, platform off, no obstacle point).
  const auto pair = [&f](const char* name, bool measured, double m, std::uint64_t intrusions, bool last) {
    if (measured) std::fprintf(f, "\"%s\": {\"min_m\": %.6f, \"intrusion_ticks\": %" PRIu64 "}%s", name, m, intrusions, last ? "" : ", ");
    else std::fprintf(f, "\"%s\": {\"min_m\": null, \"intrusion_ticks\": %" PRIu64 "}%s", name, intrusions, last ? "" : ", ");
  };
  std::fprintf(f, ",\n  \"clearance\": {");
  pair("environment", s.clearance_measured, s.min_clearance_m, s.intrusions, false);
  pair("self", s.self_clearance_measured, s.self_clearance_m, s.self_intrusions, false);
  pair("platform", s.platform_clearance_measured, s.platform_clearance_m, s.platform_intrusions, true);
  std::fprintf(f, "}");
  // Oscillation in a field (oscillation.hpp): null when the arm was never in a field (nothing measured).
  if (s.oscillation_field_ticks == 0) {
    std::fprintf(f, ",\n  \"oscillation\": null");
  } else {
    char joint[24] = "null";
    if (s.oscillation_joint >= 0) std::snprintf(joint, sizeof joint, "\"J%d\"", s.oscillation_joint + 1);
    std::fprintf(f, ",\n  \"oscillation\": {\"worst_reversals_per_window\": %u, \"joint\": %s, \"field_ticks\": %" PRIu64 "}",
                 s.oscillation_reversals, joint, s.oscillation_field_ticks);
  }
  // The wire-to-wire e-stop figures (null where nothing was measured, the reason in estop_wire_status).
  if (s.estop_wire.reference >= 0) {
    const WireReaction& w = s.estop_wire;
    const std::pair<const char*, const WireFigure*> figs[] = {{"blast_valve_off", &w.blast_valve_off},
                                                              {"drive_enable_off", &w.drive_enable_off},
                                                              {"robot_hold", &w.robot_hold},
                                                              {"zero_force", &w.zero_force}};
    const char* keys[] = {"estop_wire_ms", "estop_wire_ticks", "estop_wire_status"};
    for (int k = 0; k < 3; ++k) {
      std::fprintf(f, ",\n  \"%s\": {", keys[k]);
      for (std::size_t i = 0; i < std::size(figs); ++i) {
        const WireFigure& g = *figs[i].second;
        std::fprintf(f, "%s\"%s\": ", i ? ", " : "", figs[i].first);
        if (k == 2) std::fprintf(f, "\"%s\"", to_string(g.status));
        else if (!g.measured()) std::fprintf(f, "null");
        else if (k == 0) std::fprintf(f, "%.3f", g.ms());
        else std::fprintf(f, "%" PRId64, g.ticks(hal::kNsPerMs));
      }
      std::fprintf(f, "}");
    }
    if (w.robot_last_joint.measured()) std::fprintf(f, ",\n  \"estop_wire_last_joint_ms\": %.3f", w.robot_last_joint.ms());
  }
  for (const auto& [key, value] : s.figures) {
    if (std::isfinite(value)) std::fprintf(f, ",\n  \"%s\": %.4f", escape(key).c_str(), value);
    else std::fprintf(f, ",\n  \"%s\": null", escape(key).c_str());
  }
  std::fprintf(f, "\n}\n");
  return std::fclose(f) == 0;
}

std::string format_summary(const ScenarioSummary& s) {
  char clearance[64];
  if (s.clearance_measured) std::snprintf(clearance, sizeof clearance, "%.1f mm (to D_min)", s.min_clearance_m * 1e3);
  else std::snprintf(clearance, sizeof clearance, "n/a (no obstacle point in range of any field)");
  char hash[40];
  if (s.telemetry_hashed && s.telemetry_records > 0) std::snprintf(hash, sizeof hash, "%016" PRIx64, s.telemetry_hash);
  else std::snprintf(hash, sizeof hash, "n/a (%s)", s.telemetry_records > 0 ? "not hashed" : "no record");
  // Nothing measured is printed as such, never as 0: without a control task (table-4-1: the robot link
  // alone; table-5-8-hfsc: the haptic loop alone) the controller's figures below were not measured.
  const char* no_task = "n/a (no control task in this scenario)";
  const bool c = s.control_task_ran;
  char stepbuf[96];
  std::snprintf(stepbuf, sizeof stepbuf, "p50 %.1f us, p99 %.1f us, max %.1f us (host CPU)", s.step_p50_us, s.step_p99_us,
                s.step_max_us);
  const std::string step = !c ? no_task : s.step_max_us > 0.0 ? std::string(stepbuf) : std::string("n/a (no control-task step timed)");
  char forcebuf[96];
  std::snprintf(forcebuf, sizeof forcebuf, "%.2f .. %.2f N (%.3f .. %.3f kgf)", s.haptic_force_min_n, s.haptic_force_max_n,
                s.haptic_force_min_n / 9.80665, s.haptic_force_max_n / 9.80665);
  const std::string force = !c ? no_task : s.haptic_force_max_n > 0.0 ? std::string(forcebuf) : std::string("n/a (no force rendered)");
  char estopbuf[160];
  std::snprintf(estopbuf, sizeof estopbuf,
                "%" PRIu64 " press(es); controller-internal: gates off %" PRIu64 " tick(s) after its input, %" PRIu64
                " ms after the button",
                s.estop_presses, s.estop_reaction_ticks, s.estop_press_to_gate_ticks);
  const std::string estop = !c ? no_task : s.estop_presses > 0 ? std::string(estopbuf) : std::string("no press in this scenario");
  char motionbuf[160];
  std::snprintf(motionbuf, sizeof motionbuf, "mean end-effector speed %.3f m/s; blasting %.1f s; path %.2f of %.2f m",
                s.mean_ee_speed_mps, s.blast_s, s.path_completed_m, s.path_length_m);
  const std::string motion = c ? std::string(motionbuf) : std::string(no_task);
  char tickbuf[48];
  if (s.tick_s >= 1e-3) std::snprintf(tickbuf, sizeof tickbuf, "%.0f ms", s.tick_s * 1e3);
  else std::snprintf(tickbuf, sizeof tickbuf, "%.0f us", s.tick_s * 1e6);
  char runsbuf[48] = "";
  if (s.runs > 1) std::snprintf(runsbuf, sizeof runsbuf, ", summed over its %u runs", s.runs);
  const std::string negative =
      s.negative_control.empty() ? std::string() : " (negative control " + s.negative_control + ": its criteria must fail)";
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "%s%s: %s\n"
                "  ticks                 %" PRIu64 " lockstep steps of %s = %.1f s simulated%s, in %.1f s of wall time\n"
                "  overruns              %" PRIu64 "\n"
                "  minimum clearance     %s\n"
                "  intrusions into D_min %" PRIu64 " ticks\n"
                "  haptic force          %s\n"
                "  e-stop                %s\n"
                "  step time             %s\n"
                "  motion                %s\n"
                "  telemetry             %" PRIu64 " records, %" PRIu64 " lost, hash %s\n"
                "  final state           %s\n",
                s.name.c_str(), negative.c_str(), s.passed ? "PASSED" : "FAILED", s.ticks, tickbuf, s.simulated_s,
                runsbuf, s.wall_s, s.overruns, clearance, s.intrusions, force.c_str(), estop.c_str(), step.c_str(),
                motion.c_str(), s.telemetry_records, s.telemetry_dropped, hash, s.final_state.c_str());
  std::string out = buf;
  {
    char pairs[256];
    char self_c[48] = "n/a (no pair configured)", plat_c[48] = "n/a (platform off)";
    if (s.self_clearance_measured) std::snprintf(self_c, sizeof self_c, "%.1f mm", s.self_clearance_m * 1e3);
    if (s.platform_clearance_measured) std::snprintf(plat_c, sizeof plat_c, "%.1f mm", s.platform_clearance_m * 1e3);
    std::snprintf(pairs, sizeof pairs, "  self / platform       minimum clearance %s / %s; intrusions %" PRIu64 " / %" PRIu64 " ticks\n",
                  self_c, plat_c, s.self_intrusions, s.platform_intrusions);
    out += pairs;
  }
  if (s.oscillation_field_ticks == 0) {
    out += "  oscillation in field  n/a (the arm was never in a field)\n";
  } else {
    char osc[160];
    if (s.oscillation_joint < 0)
      std::snprintf(osc, sizeof osc, "  oscillation in field  no swing reversed (%" PRIu64 " ticks in a field)\n",
                    s.oscillation_field_ticks);
    else
      std::snprintf(osc, sizeof osc, "  oscillation in field  worst J%d: %u speed reversals above %.0f °/s in one %.0f s window "
                    "(%u fail it; %" PRIu64 " ticks in a field)\n",
                    s.oscillation_joint + 1, s.oscillation_reversals, OscillationParams{}.speed_threshold * 180.0 / 3.14159265358979323846,
                    OscillationParams{}.window_ticks * 1e-3, OscillationParams{}.reversals, s.oscillation_field_ticks);
    out += osc;
  }
  if (s.estop_wire.reference >= 0) {
    // On the wires, in the mocks' clock, from the press frame on the CAN bus.
    const WireReaction& w = s.estop_wire;
    out += "  e-stop on the wires  (from the press frame on the CAN bus, mock clock)\n";
    out += "    blast valve off (RPDO)         " + format_wire_figure(w.blast_valve_off, hal::kNsPerMs) + "\n";
    out += "    drive enable off (RPDO)        " + format_wire_figure(w.drive_enable_off, hal::kNsPerMs) + "\n";
    out += "    robot hold ($H on the serial)  " + format_wire_figure(w.robot_hold, hal::kNsPerMs) + "\n";
    out += "    zero force (Falcon packet)     " + format_wire_figure(w.zero_force, hal::kNsPerMs) + "\n";
  }
  for (const auto& [key, value] : s.figures) {
    char line[160];
    if (std::isfinite(value)) std::snprintf(line, sizeof line, "  %-21s %.3f\n", key.c_str(), value);
    else std::snprintf(line, sizeof line, "  %-21s n/a (not measured)\n", key.c_str());
    out += line;
  }
  for (const auto& f : s.failures) out += "  FAILED: " + f + "\n";
  return out;
}

}  // namespace vf2::hil
