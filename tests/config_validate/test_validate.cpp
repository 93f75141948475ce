// The cross-section validation rules: one failing fixture per rule, asserting the exact message
// (file, line, key, value, the allowed range and the thesis's reason). Expected numbers are worked by
// hand in the comments.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "vf2/config/config.hpp"
#include "vf2/config/validate.hpp"
#include "vf2/testing/read_file.hpp"

using namespace vf2;
using namespace vf2::config;

namespace {
std::string slurp(const std::string& path) { return vf2::testing::read_text_file(path); }
LoadResult fixture(const std::string& name) {
  return load_config(slurp(std::string(VF2_FIXTURE_DIR) + "/" + name), name);
}
std::string only_error(const LoadResult& r) {
  INFO(r.diagnostics.to_string());
  REQUIRE(r.diagnostics.errors.size() == 1);
  return format(r.diagnostics.errors.front());
}
bool has_warning_key(const Diagnostics& d, const std::string& key) {
  for (const auto& w : d.warnings)
    if (w.key == key) return true;
  return false;
}
}  // namespace

TEST_CASE("(4.36) bound: 13.8·K_att/(K_s·Er_min), hand-worked", "[validate][4.36]") {
  // K_att = 5 N, K_s = 200 1/m, Er_min = 0.05 m: d_sat = 13.8/200 = 0.069 m;
  // K_s·K_att·d_sat²/(13.8·Er) = 200·5·0.004761/(0.69) = 6.9 N.
  CHECK(no_penetration_min_k_f(5.0, 200.0, 0.05) == Approx(6.9).epsilon(1e-12));
  // Thesis Fig. 4.15-like gains: K_att = 20, K_s = 100, Er = 0.1 → 13.8·20/(100·0.1) = 27.6 N.
  CHECK(no_penetration_min_k_f(20.0, 100.0, 0.1) == Approx(27.6).epsilon(1e-12));
}

TEST_CASE("An empty document is valid (defaults satisfy every blocking rule)", "[validate]") {
  const LoadResult r = load_config("", "empty.toml");
  INFO(r.diagnostics.to_string());
  REQUIRE(r.ok());
  // The default link (closed loop, 38,400 baud, 20 ms) only stretches to 41.5 ms: a warning.
  CHECK(has_warning_key(r.diagnostics, "robot_link.period_ms"));
}

TEST_CASE("Rule: no-penetration constraint (4.36) refuses a weak K_f", "[validate][4.36]") {
  const LoadResult r = fixture("violates_4_36.toml");
  CHECK(only_error(r) ==
        "violates_4_36.toml:3: key 'vf2.k_f_n' = 5.0: violates the no-penetration constraint (4.36) "
        "K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = 6.9 N, evaluated at Er = er_min_mm = 50 mm and "
        "‖p_e − p_t‖ = 13.8/K_s = 69 mm (where the linear estimate E_af·d of (4.30) reaches K_att; beyond it the "
        "sigmoid (3.28) is saturated) with K_att = k_att1_n = 5 N, K_s = k_s_per_m = 200 1/m; allowed: "
        "k_f_n ≥ 6.9 (or lower k_att1_n, raise k_s_per_m or er_min_mm). Why: the field's potential energy must "
        "exceed the attractive spring's, else the attractive force pushes a link through an obstacle (thesis "
        "§4.4.1, Fig. 4.15 (b))");
}

TEST_CASE("Rule (4.36) with er_mode = \"fixed\" uses er_fixed, not er_min (issue #17)", "[validate][4.36]") {
  // K_att = 20 N, K_s = 200 1/m, er_fixed = 40 mm: 13.8·20/(200·0.04) = 34.5 N > K_f = 30 N. With er_min = 50 mm the
  // check computed 27.6 N and let K_f = 30 N pass.
  const LoadResult r = fixture("violates_4_36_fixed.toml");
  CHECK(only_error(r) ==
        "violates_4_36_fixed.toml:5: key 'vf2.k_f_n' = 30.0: violates the no-penetration constraint (4.36) "
        "K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = 34.5 N, evaluated at Er = er_fixed_mm = 40 mm (er_mode = \"fixed\") "
        "and ‖p_e − p_t‖ = 13.8/K_s = 69 mm (where the linear estimate E_af·d of (4.30) reaches K_att; beyond it the "
        "sigmoid (3.28) is saturated) with K_att = k_att1_n = 20 N, K_s = k_s_per_m = 200 1/m; allowed: "
        "k_f_n ≥ 34.5 (or lower k_att1_n, raise k_s_per_m or er_fixed_mm). Why: the field's potential energy must "
        "exceed the attractive spring's, else the attractive force pushes a link through an obstacle (thesis "
        "§4.4.1, Fig. 4.15 (b))");
  CHECK(no_penetration_min_k_f(20.0, 200.0, 0.05) == Approx(27.6).epsilon(1e-12));  // what er_min gave
}

TEST_CASE("Rule (4.36) for the self-collision field at its own depth self_er", "[validate][4.36]") {
  // Defaults K_att = 5 N, K_s = 200 1/m, self_er = 40 mm: 13.8·5/(200·0.04) = 8.625 N > 8 N.
  const LoadResult r = fixture("violates_4_36_self.toml");
  CHECK(only_error(r) ==
        "violates_4_36_self.toml:3: key 'vf2.k_f_self_n' = 8.0: violates the no-penetration constraint (4.36) "
        "K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = 8.625 N, evaluated at Er = self_er_mm = 40 mm (the fixed depth "
        "between links, (3.66)) and ‖p_e − p_t‖ = 13.8/K_s = 69 mm (where the linear estimate E_af·d of (4.30) "
        "reaches K_att; beyond it the sigmoid (3.28) is saturated) with K_att = k_att1_n = 5 N, K_s = k_s_per_m = "
        "200 1/m; allowed: k_f_self_n ≥ 8.625 (or lower k_att1_n, raise k_s_per_m or self_er_mm). Why: the field's "
        "potential energy must exceed the attractive spring's, else the attractive force pushes a link through "
        "another link (thesis §4.4.1, Fig. 4.15 (b))");
  CHECK(load_config("[vf2]\nk_f_self_n = 8.625\n", "at_bound.toml").ok());
}

TEST_CASE("Rule (4.36) for the platform field at its fixed depth platform_er", "[validate][4.36]") {
  // platform_er = 15 mm: 13.8·5/(200·0.015) = 23 N > K_f_platform = 20 N (default, so the error is reported
  // at the depth's line).
  const LoadResult r = fixture("violates_4_36_platform.toml");
  CHECK(only_error(r) ==
        "violates_4_36_platform.toml:3: key 'vf2.k_f_platform_n' = 20 (default): violates the no-penetration "
        "constraint (4.36) K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = 23 N, evaluated at Er = platform_er_mm = 15 mm "
        "(the fixed depth toward the platform, (3.71)) and ‖p_e − p_t‖ = 13.8/K_s = 69 mm (where the linear "
        "estimate E_af·d of (4.30) reaches K_att; beyond it the sigmoid (3.28) is saturated) with K_att = k_att1_n "
        "= 5 N, K_s = k_s_per_m = 200 1/m; allowed: k_f_platform_n ≥ 23 (or lower k_att1_n, raise k_s_per_m or "
        "platform_er_mm). Why: the field's potential energy must exceed the attractive spring's, else the "
        "attractive force pushes a link through the platform (thesis §4.4.1, Fig. 4.15 (b))");
  CHECK(load_config("[vf2]\nplatform_er_mm = 15.0\nk_f_platform_n = 23\n", "at_bound.toml").ok());
}

TEST_CASE("Rule (4.36) with the held spot's slope when it is the smaller one (issue #17)", "[validate][4.36]") {
  // k_s_held_per_m = 100 1/m < k_s_per_m = 200: (4.36) needs 13.8·K_att/(K_s·Er) = 13.8·5/(100·0.05) = 13.8 N for
  // the environment (K_f 12 N fails) and 13.8·5/(100·0.04) = 17.25 N between links (K_f_self 10 N fails).
  const LoadResult r = load_config("[vf2]\nk_s_held_per_m = 100\nk_f_n = 12\n", "held.toml");
  REQUIRE(r.diagnostics.errors.size() == 2);
  const std::string env = format(r.diagnostics.errors[0]);
  INFO(env);
  CHECK(env.rfind("held.toml:3: key 'vf2.k_f_n' = 12: violates the no-penetration constraint (4.36) "
                  "K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = 13.8 N, evaluated at Er = er_min_mm = 50 mm and "
                  "‖p_e − p_t‖ = 13.8/K_s = 138 mm", 0) == 0);
  CHECK(env.find("K_s = k_s_held_per_m = 100 1/m; allowed: k_f_n ≥ 13.8 (or lower k_att1_n, raise k_s_held_per_m or "
                 "er_min_mm)") != std::string::npos);
  CHECK(format(r.diagnostics.errors[1]).find("key 'vf2.k_f_self_n' = 10 (default): violates the no-penetration "
                                             "constraint (4.36) K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = 17.25 N") !=
        std::string::npos);
  // The shipped held slope (2000 1/m) is steeper than k_s_per_m: (4.36) is then bound by k_s_per_m, 6.9 N.
  CHECK(load_config("[vf2]\nk_s_held_per_m = 2000\nk_f_n = 6.9\n", "held.toml").ok());
  CHECK_FALSE(load_config("[vf2]\nk_s_held_per_m = 2000\nk_f_n = 6.8\n", "held.toml").ok());
}

TEST_CASE("Rule (4.36): K_f exactly at the bound passes", "[validate][4.36]") {
  const LoadResult r = load_config("[vf2]\nk_f_n = 6.9\n", "at_bound.toml");
  INFO(r.diagnostics.to_string());
  CHECK(r.ok());
}

TEST_CASE("Rule: haptic passivity at the loop rate is a warning, not an error", "[validate][passivity]") {
  const LoadResult r = fixture("passivity.toml");
  INFO(r.diagnostics.to_string());
  REQUIRE(r.ok());  // non-blocking
  REQUIRE(has_warning_key(r.diagnostics, "haptic.k_vir_N_per_m"));
  for (const auto& w : r.diagnostics.warnings)
    if (w.key == "haptic.k_vir_N_per_m") {
      CHECK(w.line == 3);
      CHECK(format(w).rfind("passivity.toml:3: key 'haptic.k_vir_N_per_m' = 5000: stiffness at the hand", 0) == 0);
      CHECK(format(w).find("exceeds the passivity bound 2b/T = 2000 N/m") != std::string::npos);  // 2·1/0.001
    }
}

TEST_CASE("Rule: closed loop at 38,400 baud cannot make 10 ms — says so and says what would", "[validate][link]") {
  // T(149) = 149·10/38400 = 38.802 ms, + 2.7 ms = 41.502 ms → 41.51 ms (every bound rounded up to 0.01 ms,
  // one resolution for every figure). 115200 baud: 12.934 + 2.7 = 15.634 → 15.64 ms > 10 ms, so no baud fits
  // closed loop; open loop at 115200: T(66) = 5.729 → 5.73 ms ≤ 10 ms.
  const LoadResult r = fixture("closed_loop_10ms.toml");
  CHECK(only_error(r) ==
        "closed_loop_10ms.toml:5: key 'robot_link.period_ms' = 10.0: closed loop at 38400 baud cannot make a 10 ms "
        "period: one exchange ($J + $Q out, $S back = 149 bytes) takes 38.81 ms on the wire + 2.7 ms controller "
        "response = 41.51 ms (thesis §4.5.2, §4.5.3.2); allowed: period_ms ≥ 41.51 at this baud. What would: "
        "period_ms = 41.51, or no standard baud makes a 10 ms closed loop (115200 baud needs 15.64 ms); mode = "
        "\"open_loop\" at 115200 baud would (one $J takes 5.73 ms)");
}

TEST_CASE("Rule: closed loop names the baud that would fit a longer period", "[validate][link]") {
  // 20 ms: 57600 → 25.87 + 2.7 = 28.6 ms no; 115200 → 15.6 ms yes.
  const LoadResult r = load_config("[robot_link]\nmode = \"closed_loop\"\nbaud = 38400\nperiod_ms = 20.0\n", "l.toml");
  const std::string e = only_error(r);
  CHECK(e.find("What would: period_ms = 41.51, or baud = 115200 (a closed-loop exchange then takes 15.64 ms)") !=
        std::string::npos);
  CHECK(load_config("[robot_link]\nmode = \"closed_loop\"\nbaud = 115200\nperiod_ms = 16.0\n", "ok.toml").ok());
}

TEST_CASE("Rule: safety_io category-1 stop ≥ the supervisor's stop timeout", "[validate][stop]") {
  const LoadResult r = fixture("stop_times.toml");
  CHECK(only_error(r) ==
        "stop_times.toml:3: key 'safety_io.category1_stop_ms' = 1200 (default): is shorter than the supervisor's "
        "stop timeout safety.stop_timeout_s = 1.5 s; allowed: ≥ 1500 ms. Why: the I/O node's drive-enable drop is "
        "the backstop behind a category-1 stop (decelerate, then cut power); shorter, it cuts the drives while the "
        "arm is still braking under control");
  CHECK(load_config("[safety]\nstop_timeout_s = 1.5\n[safety_io]\ncategory1_stop_ms = 1500\n", "ok.toml").ok());
}

TEST_CASE("Rule: capsules must cover every link", "[validate][capsules]") {
  // Link 1 (J1 at frame 1, J2 at frame 4) spans frames 0 to 3; the first capsule left starts at 4.
  const LoadResult r = fixture("uncovered_link.toml");
  CHECK(only_error(r) ==
        "uncovered_link.toml:2: key 'capsules.link': no environment capsule covers link 1 (moved by J1, frames 0 to "
        "3); allowed: every link inside at least one [[capsules.link]] with environment = true spanning those "
        "frames. Why: the repulsive field acts only on bounding volumes (D_min, §3.5.2); an uncovered link can hit "
        "the structure");
}

TEST_CASE("Rule: an EB capsule's D_min must cover its link (3.39)", "[validate][capsules][eb]") {
  // Nozzle tip: L = 97 mm, r_c = 30 mm. K_p·L = 1.05·97 = 101.85 mm < L + 2 r_c = 157 mm; the smallest covering
  // K_p is 1 + 60/97 = 1.618557 → 1.6186 (rounded up).
  const LoadResult r = fixture("eb_uncovered.toml");
  CHECK(only_error(r) ==
        "eb_uncovered.toml:54: key 'capsules.link[7].k_p' = 1.05: capsule 'nozzle_tip' (shape = \"eb\"): D_min does "
        "not cover the link: K_p·L = 101.85 mm < L + 2·radius_mm = 157 mm (L = 97 mm, its axis at the shortest); "
        "allowed: k_p ≥ 1.6186, or k_p = 0 (derived: 1 + 2·radius_mm/L). Why: (3.39)'s K_p must make D_min cover the "
        "whole body of the link; an obstacle inside the link but outside D_min gets no force from (3.45)");
  std::string text = slurp(std::string(VF2_FIXTURE_DIR) + "/eb_uncovered.toml");
  const auto pos = text.find("k_p = 1.05");
  REQUIRE(pos != std::string::npos);
  std::string covering = text;
  covering.replace(pos, 10, "k_p = 1.6186");
  const LoadResult ok1 = load_config(covering, "covering.toml");
  INFO(ok1.diagnostics.to_string());
  CHECK(ok1.ok());
  std::string derived = text;
  derived.erase(pos, 10);  // k_p left out: derived
  CHECK(load_config(derived, "derived.toml").ok());
}

TEST_CASE("Rule: joint limits inside the VM-6083 model's (Table 3.1)", "[validate][limits]") {
  std::string text = slurp(std::string(VF2_CONFIG_DIR) + "/vm6083.toml");
  const auto pos = text.find("min_deg = -170.0\nmax_deg = 170.0");
  REQUIRE(pos != std::string::npos);
  text.replace(pos, 16, "min_deg = -180.0");
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
  const LoadResult r = load_config(text, "limits.toml");
  CHECK(only_error(r) == "limits.toml:" + std::to_string(line) +
                             ": key 'robot.joints[0].min_deg' = -180.0: lower limit is outside the mechanical range of "
                             "the VM-6083 model (Table 3.1, J1); allowed: inside [-170, 170] deg. Why: the controller "
                             "plans within these limits; beyond the mechanical range the arm faults or hits its stops");
  // A narrower range (a site restriction) is fine.
  std::string narrow = slurp(std::string(VF2_CONFIG_DIR) + "/vm6083.toml");
  narrow.replace(narrow.find("min_deg = -170.0\nmax_deg = 170.0"), 32, "min_deg = -120.0\nmax_deg = 120.0");
  CHECK(load_config(narrow, "narrow.toml").ok());
}

TEST_CASE("Rules against the map: capacity, grid bounds, hash", "[validate][map]") {
  const LoadResult r = fixture("small_map.toml");
  REQUIRE(r.ok());
  MapSummary m;
  m.source = "scan.vf2map";
  m.point_count = 150;
  m.bounds_min = Vec3(-0.5, -0.5, 0.0);
  m.bounds_max = Vec3(1.2, 0.5, 0.9);
  m.hash = "blake2b-256:1111111111111111111111111111111111111111111111111111111111111111";
  Diagnostics parse_diag;
  const auto parsed = parse_toml(slurp(std::string(VF2_FIXTURE_DIR) + "/small_map.toml"), "small_map.toml", parse_diag);
  REQUIRE(parsed);
  const toml::table& t = *parsed;
  Diagnostics d;
  validate_against_map(r.config, &t, "small_map.toml", d, m);
  REQUIRE(d.errors.size() == 3);
  CHECK(format(d.errors[0]) ==
        "small_map.toml:5: key 'map.max_points' = 100: the map scan.vf2map has 150 points; allowed: max_points ≥ "
        "150. Why: the point cloud P_ob is allocated once at init (§4.4.3) and a map that does not fit is refused "
        "at start");
  CHECK(format(d.errors[1]) ==
        "small_map.toml:4: key 'map.bounds_max_mm' = [1000.0, 1000.0, 1000.0]: the map scan.vf2map extends to x = "
        "1200 mm, outside the voxel grid [-1000, 1000] mm; allowed: the grid must contain the map's bounds. Why: "
        "points outside the voxel index (4.37)-(4.39) are not found by the nearest-point query, so the robot would "
        "not be repelled by them");
  CHECK(format(d.errors[2]) ==
        "small_map.toml:6: key 'map.hash' = \"blake2b-256:0000000000000000000000000000000000000000000000000000000000000000\": "
        "is not the hash of scan.vf2map (blake2b-256:1111111111111111111111111111111111111111111111111111111111111111); "
        "allowed: the hash `vf2map info` prints for the map used. Why: the configuration was validated against that "
        "map, and the daemon refuses any other");
  // A map that fits: no finding.
  m.point_count = 100;
  m.bounds_max = Vec3(1.0, 0.5, 0.9);
  m.hash = r.config.map_file.hash;
  Diagnostics ok;
  validate_against_map(r.config, &t, "small_map.toml", ok, m);
  CHECK(ok.errors.empty());
}

TEST_CASE("[map] hash must be blake2b-256:<64 lower-case hex>", "[validate][map]") {
  const LoadResult r = load_config("[map]\nhash = \"md5:abc\"\n", "h.toml");
  CHECK(only_error(r) == "h.toml:2: key 'map.hash' = \"md5:abc\": must be \"blake2b-256:<64 lower-case hex digits>\" "
                         "(vf2map info prints it)");
}

TEST_CASE("[board], [telemetry], [safety] read and range-check", "[validate][sections]") {
  const LoadResult r = load_config(
      "[board]\nname = \"bridge_pc\"\n[telemetry]\ncsv = \"/var/log/vf2/t.csv\"\nring_capacity = 8192\n"
      "[safety]\noverrun_budget_per_s = 3\n",
      "s.toml");
  INFO(r.diagnostics.to_string());
  REQUIRE(r.ok());
  CHECK(r.config.board.kind == BoardKind::BridgePc);
  CHECK(r.config.telemetry.csv_path == "/var/log/vf2/t.csv");
  CHECK(r.config.telemetry.ring_capacity == 8192);
  CHECK(r.config.safety.overrun_budget_per_s == 3);
  CHECK(only_error(load_config("[telemetry]\nring_capacity = 1000\n", "t.toml")) ==
        "t.toml:2: key 'telemetry.ring_capacity' = 1000: must be a power of two (16 .. 16777216)");
  CHECK_FALSE(load_config("[board]\nname = \"laptop\"\n", "b.toml").ok());
}

TEST_CASE("The shipped site and sim configurations are valid, the example violation is not", "[validate][shipped]") {
  for (const char* name : {"sim.toml", "bridge_pc.toml"}) {
    const LoadResult r = load_config(slurp(std::string(VF2_CONFIG_DIR) + "/" + name), name);
    INFO(name << "\n" << r.diagnostics.to_string());
    CHECK(r.ok());
    CHECK(r.diagnostics.warnings.empty());  // shipped examples are clean
  }
  const LoadResult bad =
      load_config(slurp(std::string(VF2_CONFIG_DIR) + "/examples/violates_4_36.toml"), "violates_4_36.toml");
  REQUIRE_FALSE(bad.ok());
  CHECK(format(bad.diagnostics.errors.front()).find("violates the no-penetration constraint (4.36)") != std::string::npos);
}

TEST_CASE("Every section is in the schema", "[validate][schema]") {
  const SchemaSink s = config_schema();
  for (const char* key : {"vf2.k_f_n", "capsules.link[].radius_mm", "platform.enabled", "map.file", "map.hash",
                          "map.max_points", "haptic.k_vir_N_per_m", "safety.stop_timeout_s",
                          "safety.overrun_budget_per_s", "board.name", "telemetry.csv", "telemetry.ring_capacity",
                          "robot_link.period_ms", "safety_io.category1_stop_ms"}) {
    bool found = false;
    for (const auto& k : s.keys) found = found || k.path == key;
    INFO(key);
    CHECK(found);
  }
}

TEST_CASE("Falcon plausibility bound: ceil(K·v·1 ms + 1) counts/ms, hand-worked", "[validate][falcon]") {
  // K = 74,496 counts/m (the worst point of the ±40 mm workspace, recomputed from the kinematics in
  // tests/drivers_falcon). v = 3 m/s: 74,496·0.003 = 223.488 counts in 1 ms, + 1 count → 225.
  CHECK(kFalconMaxCountsPerMetre == 74496.0);
  CHECK(falcon_min_counts_per_ms(3.0) == 225);
  CHECK(falcon_min_counts_per_ms(1.0) == 76);    // 74.496 + 1 = 75.496
  CHECK(falcon_min_counts_per_ms(2.0) == 150);   // 148.992 + 1
  CHECK(falcon_min_counts_per_ms(4.0) == 299);   // 297.984 + 1
  CHECK(falcon_min_counts_per_ms(100.0) == 7451);  // 7449.6 + 1, inside the key's range [0, 32767]
  // The default accepts the default speed: 280 ≥ 225.
  CHECK(FalconConfig{}.io.max_counts_per_ms == 280);
  CHECK(FalconConfig{}.io.max_counts_per_ms >= falcon_min_counts_per_ms(haptic::ForceLimitParams{}.max_device_speed_m_per_s));
}

TEST_CASE("Rule: the Falcon's plausibility bound must accept the force limiter's device speed", "[validate][falcon]") {
  // The old default 64 accepts (64 − 1)/74.496 = 0.846 m/s at the worst point — the limiter says 3 m/s.
  const LoadResult r = load_config("[falcon.io]\nmax_counts_per_ms = 64\n", "f.toml");
  CHECK(only_error(r) ==
        "f.toml:2: key 'falcon.io.max_counts_per_ms' = 64: is below what the force limiter's "
        "haptic.max_device_speed_m_per_s = 3 m/s needs: a grip at that speed moves an encoder by up to 223.49 "
        "counts per ms (74496 counts/m at the worst point of the ±40 mm workspace) + 1 count of quantisation = "
        "225 counts/ms; allowed: max_counts_per_ms ≥ 225 (or 0 = off), or lower haptic.max_device_speed_m_per_s "
        "to ≤ 0.84 m/s. Why: the driver drops a packet faster than its bound and two in a row are a lost device "
        "(Hold), so an operator moving fast but physically plausibly would lose Teleop");
  CHECK_FALSE(load_config("[falcon.io]\nmax_counts_per_ms = 224\n", "f.toml").ok());
  CHECK(load_config("[falcon.io]\nmax_counts_per_ms = 225\n", "f.toml").ok());
  CHECK(load_config("[falcon.io]\nmax_counts_per_ms = 0\n", "f.toml").ok());  // off: nothing dropped
  // A slower limiter makes a smaller driver bound consistent: 1 m/s needs 76.
  CHECK(load_config("[haptic]\nmax_device_speed_m_per_s = 1.0\n[falcon.io]\nmax_counts_per_ms = 76\n", "f.toml").ok());
  CHECK_FALSE(load_config("[haptic]\nmax_device_speed_m_per_s = 1.0\n[falcon.io]\nmax_counts_per_ms = 75\n", "f.toml").ok());
}

TEST_CASE("Rule: Falcon plausibility — a faster limiter refuses the default driver bound, at the speed's line",
          "[validate][falcon]") {
  // 4 m/s: 297.984 + 1 → 299 > 280; 280 accepts (280 − 1)/74.496 = 3.745 m/s → "≤ 3.74".
  const LoadResult r = load_config("[haptic]\nmax_device_speed_m_per_s = 4.0\n", "f.toml");
  CHECK(only_error(r) ==
        "f.toml:2: key 'falcon.io.max_counts_per_ms' = 280 (default): is below what the force limiter's "
        "haptic.max_device_speed_m_per_s = 4 m/s needs: a grip at that speed moves an encoder by up to 297.98 "
        "counts per ms (74496 counts/m at the worst point of the ±40 mm workspace) + 1 count of quantisation = "
        "299 counts/ms; allowed: max_counts_per_ms ≥ 299 (or 0 = off), or lower haptic.max_device_speed_m_per_s "
        "to ≤ 3.74 m/s. Why: the driver drops a packet faster than its bound and two in a row are a lost device "
        "(Hold), so an operator moving fast but physically plausibly would lose Teleop");
}

TEST_CASE("Rule: the coverage footprint at the shortest stream spans a voxel (issue 20)", "[validate][coverage]") {
  // J7's minimum 100 mm, spread 10°: diameter 2 · 100 · tan 5° = 17.50 mm < voxel 25 mm → refused; allowed ≤ 17.4.
  const LoadResult r = load_config("[coverage]\nspread_deg = 10\n", "coverage.toml");
  const std::string e = only_error(r);
  CHECK_THAT(e, Catch::Contains("coverage.voxel_mm") && Catch::Contains("17.5 mm at q7 = 100 mm") &&
                    Catch::Contains("allowed: voxel_mm ≤ 17.4"));
  CHECK(load_config("[coverage]\nspread_deg = 10\nvoxel_mm = 17\n", "coverage.toml").ok());
  CHECK(load_config("[coverage]\nspread_deg = 10\nenabled = false\n", "coverage.toml").ok());
}
