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

const std::vector<ScenarioInfo>& scenarios() {
  static const std::vector<ScenarioInfo> list = {
      {"ibeam-blast",
       "the main job: home, arm, teleop blasting of the I-beam web, e-stop press and reset, PathFollow raster",
       run_ibeam_blast},
      {"table-4-1",
       "thesis Table 4.1 / 4.5.3: link cycle and time delay, open and closed loop, 25 and 50 %, 115200 and 38400 baud",
       run_table_4_1},
      {"field-channel",
       "thesis 4.5.4: teleop raster in the channel section; haptic force range, mean EE speed; no intrusion/overrun",
       run_field_channel},
      {"fig-3-24-hole",
       "thesis 3.7.2.1 / Fig. 3.24: through the hole of a plate to targets 2-4; within 30 mm, beyond the plate, no intrusion",
       run_fig_3_24_hole},
      {"fig-3-27-speed",
       "thesis 3.7.2.2 / Fig. 3.27: PathFollow raster on the I-beam at 15/35/75 mm/s; speed error grows with speed",
       run_fig_3_27_speed},
      {"fig-3-28-orientation",
       "thesis 3.7.2.3 / Fig. 3.28: 500 mm line at 15/35/75/115 mm/s; orientation error grows with speed",
       run_fig_3_28_orientation},
      {"fig-4-15-kf",
       "thesis 4.3 / Fig. 4.15: cursor pulled behind a wall; K_f of (4.36) holds, a violating K_f breaks through",
       run_fig_4_15_kf},
      {"table-5-8-hfsc",
       "thesis Tables 5.7/5.8 (5.4.2): circular track, 4 widths x 3 damping levels, with/without HFSC; sigma and IP",
       run_table_5_8_hfsc},
      {"fig-4-12-mapping",
       "thesis Fig. 4.12/4.13 (4.3): rectangle on the I-beam web, workspace enlarging, drifting, back to its size",
       run_fig_4_12_mapping},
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
  std::fprintf(f,
               "],\n  \"ticks\": %" PRIu64 ",\n  \"simulated_s\": %.3f,\n  \"wall_s\": %.3f,\n  \"overruns\": %" PRIu64
               ",\n  \"min_clearance_m\": %s,\n  \"intrusions\": %" PRIu64
               ",\n  \"haptic_force_min_n\": %.4f,\n  \"haptic_force_max_n\": %.4f,\n  \"estop_presses\": %" PRIu64
               ",\n  \"estop_reaction_ticks\": %" PRIu64 ",\n  \"estop_press_to_gate_ticks\": %" PRIu64
               ",\n  \"step_p50_us\": %.2f,\n  \"step_p99_us\": %.2f,\n  \"step_max_us\": %.2f,\n  \"mean_ee_speed_mps\": %.4f"
               ",\n  \"blast_s\": %.3f,\n  \"path_completed_m\": %.4f,\n  \"path_length_m\": %.4f"
               ",\n  \"telemetry_records\": %" PRIu64 ",\n  \"telemetry_dropped\": %" PRIu64
               ",\n  \"telemetry_hash\": \"%016" PRIx64 "\",\n  \"final_state\": \"%s\",\n  \"telemetry_csv\": \"%s\"",
               s.ticks, s.simulated_s, s.wall_s, s.overruns, clearance.c_str(), s.intrusions, s.haptic_force_min_n,
               s.haptic_force_max_n, s.estop_presses, s.estop_reaction_ticks, s.estop_press_to_gate_ticks, s.step_p50_us,
               s.step_p99_us, s.step_max_us, s.mean_ee_speed_mps, s.blast_s, s.path_completed_m, s.path_length_m,
               s.telemetry_records, s.telemetry_dropped, s.telemetry_hash, escape(s.final_state).c_str(),
               escape(s.telemetry_csv).c_str());
  std::fprintf(f, ",\n  \"min_clearance_status\": \"%s\"", s.clearance_measured ? "measured" : "no obstacle in range");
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
  char hash[24];
  if (s.telemetry_records > 0) std::snprintf(hash, sizeof hash, "%016" PRIx64, s.telemetry_hash);
  else std::snprintf(hash, sizeof hash, "n/a (no record)");
  char stepbuf[96];
  std::snprintf(stepbuf, sizeof stepbuf, "p50 %.1f us, p99 %.1f us, max %.1f us (host CPU)", s.step_p50_us, s.step_p99_us,
                s.step_max_us);
  const std::string step = s.step_max_us > 0.0 ? std::string(stepbuf) : std::string("n/a (no control-task step timed)");
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "%s: %s\n"
                "  ticks                 %" PRIu64 " (%.1f s simulated, in %.1f s of wall time)\n"
                "  overruns              %" PRIu64 "\n"
                "  minimum clearance     %s\n"
                "  intrusions into D_min %" PRIu64 " ticks\n"
                "  haptic force          %.2f .. %.2f N\n"
                "  e-stop                %" PRIu64 " press(es); controller-internal: gates off %" PRIu64
                " tick(s) after its input, %" PRIu64 " ms after the button\n"
                "  step time             %s\n"
                "  mean end-effector speed %.3f m/s; blasting %.1f s; path %.2f of %.2f m\n"
                "  telemetry             %" PRIu64 " records, %" PRIu64 " lost, hash %s\n"
                "  final state           %s\n",
                s.name.c_str(), s.passed ? "PASSED" : "FAILED", s.ticks, s.simulated_s, s.wall_s, s.overruns,
                clearance, s.intrusions, s.haptic_force_min_n, s.haptic_force_max_n, s.estop_presses,
                s.estop_reaction_ticks, s.estop_press_to_gate_ticks, step.c_str(),
                s.mean_ee_speed_mps, s.blast_s, s.path_completed_m, s.path_length_m, s.telemetry_records,
                s.telemetry_dropped, hash, s.final_state.c_str());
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
