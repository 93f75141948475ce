#pragma once
// Validation beyond types and ranges: the cross-section rules a configuration must satisfy before it
// may move the robot, each with the thesis's reason in its message. Errors block (load_config is not
// ok()); warnings are reported separately and do not block.
//
//   rule                         key                          thesis / reason
//   no penetration (4.36)        vf2.k_f_n, k_f_self_n,       §4.4.1: K_f ≥ K_s·K_att·d_sat²/(13.8·Er) per field, with
//                                k_f_platform_n               the Er in force (er_fixed or er_min; self_er; platform_er)
//                                                             and the smaller of k_s_per_m, k_s_held_per_m
//   haptic passivity (warning)   haptic.k_vir_N_per_m         b > K·T/2 at the loop period (check_haptic_passivity)
//   robot-link timing            robot_link.period_ms         §4.5.2/§4.5.3: T(149)+t_r per closed-loop cycle
//   map capacities               map.max_points, bounds       §4.4.3: P_ob and the voxel grid are fixed at init
//   map hash                     map.hash                     the daemon refuses a map with another hash
//   joint limits                 robot.joints[i].min/max      Table 3.1: inside the VM-6083's mechanical limits
//   capsule coverage             capsules.link                §3.5.2: every moving link inside a D_min volume
//   EB covers its link           capsules.link[i].k_p         (3.39): K_p·L ≥ L + 2·radius_mm (or k_p = 0, derived)
//   category-1 stop              safety_io.category1_stop_ms  the I/O backstop must not cut the supervisor's stop
//   Falcon plausibility          falcon.io.max_counts_per_ms  must accept haptic.max_device_speed_m_per_s over the
//                                                             ±40 mm workspace (falcon_min_counts_per_ms)
#include <optional>
#include <string>

#include "vf2/config/reader.hpp"
#include "vf2/core/robot_model.hpp"
#include "vf2/core/types.hpp"

namespace vf2::config {

struct Config;

// What the validator needs to know of the map file (the caller reads the file; vf2::config does no I/O).
struct MapSummary {
  std::string source;         // the file, for messages
  std::size_t point_count = 0;
  Vec3 bounds_min = Vec3::Zero();  // m, base frame
  Vec3 bounds_max = Vec3::Zero();
  std::string hash;           // "blake2b-256:<hex>"
};

// Adds every violated rule to `diag`. `root` (may be null) gives the source lines of the keys;
// `map` (optional) enables the rules against the map's contents.
void validate_config(const Config& c, const toml::table* root, const std::string& file, Diagnostics& diag,
                     const std::optional<MapSummary>& map = std::nullopt);

// Only the rules against the map's contents (capacities, bounds, hash): for callers that ran
// load_config (which has no map) and then read the map file.
void validate_against_map(const Config& c, const toml::table* root, const std::string& file, Diagnostics& diag,
                          const MapSummary& map);

// The smallest K_f (N) that satisfies (4.36) for these gains: 13.8·K_att/(K_s·Er_min), i.e. (4.36) with
// ‖p_e − p_t‖ = 13.8/K_s, the distance at which the linear estimate E_af·d of (4.30) reaches K_att.
[[nodiscard]] double no_penetration_min_k_f(double k_att, double k_s, double er_min);
// Wire time of one closed-loop exchange plus the response time (s).
[[nodiscard]] double closed_loop_cycle_s(std::uint32_t baud, double response_time_s);

// An upper bound of the arm's reach from its base (m): Σ (|a_i| + |b_i|) over the chain to the end effector,
// plus the prismatic stroke where a joint drives b.
[[nodiscard]] double arm_reach_m(const RobotModel& m);
// A map whose bounds reach farther than this many arm reaches from the base was almost certainly imported
// in the wrong unit (a millimetre scan read as metres is 1000 times too large).
inline constexpr double kMapFarReachFactor = 100.0;
// The warning for such a map ("… imported in mm without --scale 0.001?"), or nothing. `vf2ctl validate` and
// `vf2map import` both use it.
[[nodiscard]] std::optional<std::string> map_scale_warning(const MapSummary& m, double reach_m);

// The source line of a dotted key (with [i] for array elements) in `root`; 0 if absent.
[[nodiscard]] std::int64_t line_of_key(const toml::table* root, const std::string& dotted);

}  // namespace vf2::config
