#include "vf2/config/validate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "vf2/config/config.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/field/forces.hpp"

namespace vf2::config {

namespace {

constexpr double kMm = kMmToM;
constexpr double kDeg = kDegToRad;

// The standard rates the reader accepts (robot_link_config.cpp).
constexpr std::uint32_t kBauds[] = {9600, 19200, 38400, 57600, 115200};

const toml::node* node_at(const toml::table* root, const std::string& dotted) {
  const toml::node* n = root;
  std::size_t i = 0;
  while (n != nullptr && i < dotted.size()) {
    if (dotted[i] == '.') {
      ++i;
      continue;
    }
    if (dotted[i] == '[') {
      const std::size_t close = dotted.find(']', i);
      if (close == std::string::npos) return nullptr;
      const std::size_t index = std::stoul(dotted.substr(i + 1, close - i - 1));
      const auto* arr = n->as_array();
      n = arr != nullptr ? arr->get(index) : nullptr;
      i = close + 1;
      continue;
    }
    std::size_t end = dotted.find_first_of(".[", i);
    if (end == std::string::npos) end = dotted.size();
    const auto* t = n->as_table();
    n = t != nullptr ? t->get(dotted.substr(i, end - i)) : nullptr;
    i = end;
  }
  return n;
}

class Rules {
 public:
  Rules(const toml::table* root, std::string file, Diagnostics& d) : root_(root), file_(std::move(file)), d_(d) {}
  void error(const std::string& key, std::string value, std::string message) {
    d_.errors.push_back(make(key, std::move(value), std::move(message)));
  }
  // When `key` is absent (defaulted), the line of `other`, the key that made it wrong.
  void error_at(const std::string& key, const std::string& other, std::string value, std::string message) {
    Diagnostic d = make(key, std::move(value), std::move(message));
    if (d.line == 0) d.line = line_of_key(root_, other);
    d_.errors.push_back(std::move(d));
  }
  void warning(const std::string& key, std::string value, std::string message) {
    d_.warnings.push_back(make(key, std::move(value), std::move(message)));
  }
  // The value as written when the key is present, else the effective (default) value.
  std::string value_of(const std::string& key, const std::string& effective) const {
    const toml::node* n = root_ != nullptr ? node_at(root_, key) : nullptr;
    return n != nullptr ? render(*n) : effective + " (default)";
  }
  bool given(const std::string& key) const { return root_ != nullptr && node_at(root_, key) != nullptr; }

 private:
  Diagnostic make(const std::string& key, std::string value, std::string message) const {
    return Diagnostic{file_, line_of_key(root_, key), key, std::move(value), std::move(message)};
  }
  const toml::table* root_;
  std::string file_;
  Diagnostics& d_;
};

std::string ms(double s) { return echo_number(std::round(s * 1e5) / 100.0); }     // 0.01 ms resolution
// A time that bounds a period, rounded up to 0.01 ms: a period written as printed always fits. One resolution
// for every figure of the message, so the figures never contradict each other (a cycle "41.5" beside a bound
// "41.6" did).
std::string ms_up(double s) { return echo_number(std::ceil(s * 1e5 - 1e-9) / 100.0); }

// (4.36), evaluated where it is tightest: the smallest field depth Er actually in force and the largest
// distance over which the attractive force still grows (beyond 13.8/K_s the sigmoid (3.28) is saturated at
// K_att). Each field has its own K_f and Er ((3.53) environment, (3.66) self, (3.71) platform; README-field.md
// says why), so each is checked with its own: the environment's Er is er_fixed with er_mode = "fixed" and
// er_min in every speed-scaled mode (their floor); the self and platform fields have fixed depths.
struct FieldDepth {
  const char* k_f_key;   // under [vf2]
  double k_f;
  const char* er_key;    // under [vf2]
  double er;
  std::string er_note;   // why this Er, for the message
  const char* through;   // what the attractive force would push the link through
};

void no_penetration(const Config& c, Rules& r) {
  const auto& p = c.vf2.params;
  const bool fixed = p.er.mode == field::ErMode::Fixed;
  const FieldDepth fields[] = {
      {"k_f_n", p.k_f, fixed ? "er_fixed_mm" : "er_min_mm", fixed ? p.er.er_fixed : p.er.er_min,
       fixed ? " (er_mode = \"fixed\")" : "", "an obstacle"},
      {"k_f_self_n", p.k_f_self, "self_er_mm", p.self_er, " (the fixed depth between links, (3.66))", "another link"},
      {"k_f_platform_n", p.k_f_platform, "platform_er_mm", p.platform_er,
       " (the fixed depth toward the platform, (3.71))", "the platform"},
  };
  // The spot's attraction has two slopes (k_s_per_m, and k_s_held_per_m while Teleop holds the spot); the
  // smaller one needs the larger K_f (13.8·K_att/(K_s·Er)), so that one is checked and named.
  const bool held_binds = p.attractive.k_s_held < p.attractive.k_s;
  const double k_s = held_binds ? p.attractive.k_s_held : p.attractive.k_s;
  const char* k_s_key = held_binds ? "k_s_held_per_m" : "k_s_per_m";
  const double d_sat = 13.8 / k_s;
  for (const FieldDepth& f : fields) {
    const double need = no_penetration_min_k_f(p.attractive.k_att1, k_s, f.er);
    if (f.k_f >= need) continue;
    const std::string key = std::string("vf2.") + f.k_f_key;
    const std::string need_s = format_number(std::round(need * 1e3) / 1e3);
    r.error_at(key, std::string("vf2.") + f.er_key, r.value_of(key, format_number(f.k_f)),
               "violates the no-penetration constraint (4.36) K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = " + need_s +
                   " N, evaluated at Er = " + f.er_key + " = " + format_number(f.er / kMm) + " mm" + f.er_note +
                   " and ‖p_e − p_t‖ = 13.8/K_s = " + format_number(std::round(d_sat / kMm * 10.0) / 10.0) +
                   " mm (where the linear estimate E_af·d of (4.30) reaches K_att; beyond it the sigmoid (3.28) is saturated) with K_att = k_att1_n = " +
                   format_number(p.attractive.k_att1) + " N, K_s = " + k_s_key + " = " + format_number(k_s) +
                   " 1/m; allowed: " + f.k_f_key + " ≥ " + need_s + " (or lower k_att1_n, raise " + k_s_key + " or " +
                   f.er_key + "). Why: the field's potential energy must exceed the attractive spring's, else the "
                   "attractive force pushes a link through " + f.through + " (thesis §4.4.1, Fig. 4.15 (b))");
  }
}

// (4.36) for the blast stream's field against restricted surfaces ([restricted]): the attractive force pulls
// the spot toward a target the operator may put on a restricted panel, so the stream field's potential
// energy must exceed the attractive spring's over its own depth Er = D_max − D_min, as for the links.
void stream_no_penetration(const Config& c, Rules& r) {
  const auto& p = c.vf2.params;
  const auto& sf = c.restricted.stream;
  if (!sf.enabled || !(sf.d_max > sf.d_min)) return;
  const double er = sf.d_max - sf.d_min;
  const double need = no_penetration_min_k_f(p.attractive.k_att1, p.attractive.k_s, er);
  if (sf.k_f >= need) return;
  const std::string need_s = format_number(std::round(need * 1e3) / 1e3);
  r.error_at("restricted.stream_k_f_n", "restricted.stream_d_max_mm", r.value_of("restricted.stream_k_f_n", format_number(sf.k_f)),
             "violates the no-penetration constraint (4.36) K_f ≥ K_s·K_att·‖p_e − p_t‖²/(13.8·Er) = " + need_s +
                 " N at Er = stream_d_max_mm − stream_d_min_mm = " + format_number(er / kMm) +
                 " mm with K_att = vf2.k_att1_n = " + format_number(p.attractive.k_att1) + " N, K_s = vf2.k_s_per_m = " +
                 format_number(p.attractive.k_s) + " 1/m; allowed: stream_k_f_n ≥ " + need_s +
                 " (or a deeper stream field). Why: else the attractive force pulls the blasting spot through the "
                 "stream field onto a restricted surface");
}

// Coverage (issue 20): the footprint at the shortest stream (J7's minimum) must span at least a voxel, or
// a spot can fall between voxel centres and blast nothing it is counted for.
void coverage_resolution(const Config& c, Rules& r) {
  const CoverageConfig& cv = c.coverage;
  if (!cv.enabled) return;
  const double q7_min = std::fmax(c.robot.joints[static_cast<std::size_t>(kJoints - 1)].min, 1e-3);
  const double radius = q7_min * std::tan(0.5 * cv.spread);
  if (2.0 * radius >= cv.voxel) return;
  r.error_at("coverage.voxel_mm", "coverage.spread_deg", r.value_of("coverage.voxel_mm", format_number(cv.voxel / kMm)),
             "is wider than the footprint at the shortest stream: diameter 2·q7_min·tan(spread/2) = " +
                 format_number(std::round(2e4 * radius) / 10.0) + " mm at q7 = " + format_number(q7_min / kMm) +
                 " mm, spread_deg = " + format_number(cv.spread / kDegToRad) + "; allowed: voxel_mm ≤ " +
                 format_number(std::floor(2e4 * radius) / 10.0) + " (or a wider spread). Why: else a footprint can "
                 "miss every voxel centre and blasted steel is counted as unblasted");
}

void link_timing(const Config& c, Rules& r) {
  const auto& l = c.robot_link;
  if (l.mode != RobotLinkMode::ClosedLoop) return;  // open loop: the reader checks T($J) ≤ period
  const double cycle = closed_loop_cycle_s(l.baud, l.response_time_s);
  if (cycle <= l.period_s + 1e-12) return;
  std::string would;
  for (std::uint32_t b : kBauds)
    if (closed_loop_cycle_s(b, l.response_time_s) <= l.period_s) {
      would = "baud = " + std::to_string(b) + " (a closed-loop exchange then takes " +
              ms_up(closed_loop_cycle_s(b, l.response_time_s)) + " ms)";
      break;
    }
  if (would.empty()) {
    would = "no standard baud makes a " + ms(l.period_s) + " ms closed loop (115200 baud needs " +
            ms_up(closed_loop_cycle_s(115200, l.response_time_s)) + " ms)";
    for (std::uint32_t b : kBauds)
      if (wire_time_s(kJointCommandBytes, b) <= l.period_s) {
        would += "; mode = \"open_loop\" at " + std::to_string(b) + " baud would (one $J takes " +
                 ms_up(wire_time_s(kJointCommandBytes, b)) + " ms)";
        break;
      }
  }
  const std::string need = ms_up(cycle);
  const std::string why = "closed loop at " + std::to_string(l.baud) + " baud cannot make a " + ms(l.period_s) +
                          " ms period: one exchange ($J + $Q out, $S back = 149 bytes) takes " +
                          ms_up(cycle - l.response_time_s) + " ms on the wire + " + ms(l.response_time_s) +
                          " ms controller response = " + need + " ms (thesis §4.5.2, §4.5.3.2)";
  // A period the technician wrote is a promise the link cannot keep: an error. The built-in default
  // (20 ms at 38,400 baud) only stretches to the exchange time: a warning, so an empty document stays valid.
  if (r.given("robot_link.period_ms"))
    r.error("robot_link.period_ms", r.value_of("robot_link.period_ms", ms(l.period_s)),
            why + "; allowed: period_ms ≥ " + need + " at this baud. What would: period_ms = " + need + ", or " + would);
  else
    r.warning("robot_link.period_ms", ms(l.period_s) + " (default)",
              "not set, and the default is too short: " + why + ", so every cycle stretches to " + need +
                  " ms. Write period_ms = " + need + " in [robot_link] to say what the link really does, or " + would);
}

void map_rules(const Config& c, const MapSummary& m, Rules& r) {
  if (m.point_count > c.map.max_points)
    r.error("map.max_points", r.value_of("map.max_points", std::to_string(c.map.max_points)),
            "the map " + m.source + " has " + std::to_string(m.point_count) + " points; allowed: max_points ≥ " +
                std::to_string(m.point_count) + ". Why: the point cloud P_ob is allocated once at init (§4.4.3) and a "
                "map that does not fit is refused at start");
  if (m.point_count > 0)
    for (int k = 0; k < 3; ++k) {
      const char axis = "xyz"[k];
      if (m.bounds_min[k] < c.map.bounds_min[k] || m.bounds_max[k] > c.map.bounds_max[k]) {
        const bool low = m.bounds_min[k] < c.map.bounds_min[k];
        const std::string key = low ? "map.bounds_min_mm" : "map.bounds_max_mm";
        r.error(key, r.value_of(key, ""),
                std::string("the map ") + m.source + " extends to " + axis + " = " +
                    format_number(std::round((low ? m.bounds_min[k] : m.bounds_max[k]) / kMm)) + " mm, outside the voxel grid [" +
                    format_number(c.map.bounds_min[k] / kMm) + ", " + format_number(c.map.bounds_max[k] / kMm) +
                    "] mm; allowed: the grid must contain the map's bounds. Why: points outside the voxel index "
                    "(4.37)-(4.39) are not found by the nearest-point query, so the robot would not be repelled by them");
        break;
      }
    }
  if (!c.map_file.hash.empty() && !m.hash.empty() && c.map_file.hash != m.hash)
    r.error("map.hash", "\"" + c.map_file.hash + "\"",
            "is not the hash of " + m.source + " (" + m.hash + "); allowed: the hash `vf2map info` prints for the map "
            "used. Why: the configuration was validated against that map, and the daemon refuses any other");
}

void joint_limits(const Config& c, Rules& r) {
  const RobotModel hw = thesis_vm6083_model();
  for (std::size_t j = 0; j < kJoints; ++j) {
    const JointSpec& a = c.robot.joints[j];
    const JointSpec& h = hw.joints[j];
    if (a.type != h.type) continue;  // a different chain: the reader's own checks apply
    const bool rev = a.type == JointType::Revolute;
    const double unit = rev ? kDeg : kMm;
    const std::string u = rev ? "deg" : "mm";
    const std::string base = "robot.joints[" + std::to_string(j) + "].";
    // append, not `"[" + std::string&&`: g++ 12 at -O3 reports a false -Wrestrict there (GCC PR 105329).
    std::string range("[");
    range.append(format_number(std::round(h.min / unit * 1e6) / 1e6))
        .append(", ")
        .append(format_number(std::round(h.max / unit * 1e6) / 1e6))
        .append("] ")
        .append(u);
    const std::string why = " of the VM-6083 model (Table 3.1, J" + std::to_string(j + 1) +
                            "); allowed: inside " + range +
                            ". Why: the controller plans within these limits; beyond the mechanical range the arm "
                            "faults or hits its stops";
    if (a.min < h.min - 1e-12)
      r.error(base + (rev ? "min_deg" : "min_mm"), r.value_of(base + (rev ? "min_deg" : "min_mm"), format_number(a.min / unit)),
              "lower limit is outside the mechanical range" + why);
    if (a.max > h.max + 1e-12)
      r.error(base + (rev ? "max_deg" : "max_mm"), r.value_of(base + (rev ? "max_deg" : "max_mm"), format_number(a.max / unit)),
              "upper limit is outside the mechanical range" + why);
  }
}

// Link j (the body moved by joint j) spans the frames from (its joint's frame − 1) to (the next joint's
// frame − 1): the bone into frame f moves with the joint at f. A capsule [frame_a, frame_b] covers it
// when the spans overlap over a length, or a single-frame capsule (with offsets) sits at its start.
void capsule_coverage(const Config& c, Rules& r) {
  const RobotModel& m = c.robot;
  for (std::size_t j = 0; j < kJoints; ++j) {
    const int lo = m.joint_frame[j] - 1;
    const int hi = j + 1 < kJoints ? m.joint_frame[j + 1] - 1 : m.frame_count;
    bool covered = false;
    for (int k = 0; k < c.capsules.count && !covered; ++k) {
      const auto& cap = c.capsules.capsules[static_cast<std::size_t>(k)];
      if (!cap.environment) continue;
      const int a = std::min(cap.frame_a, cap.frame_b), b = std::max(cap.frame_a, cap.frame_b);
      covered = (std::max(a, lo) < std::min(b, hi)) || (a == b && a >= lo && a < std::max(hi, lo + 1));
    }
    if (!covered)
      r.error("capsules.link", "", "no environment capsule covers link " + std::to_string(j + 1) + " (moved by J" +
                                       std::to_string(j + 1) + ", frames " + std::to_string(lo) + " to " +
                                       std::to_string(hi) + "); allowed: every link inside at least one [[capsules.link]] "
                                       "with environment = true spanning those frames. Why: the repulsive field acts "
                                       "only on bounding volumes (D_min, §3.5.2); an uncovered link can hit the structure");
  }
}

// EB (3.39): "K_p ... ensures that these ellipsoids will cover the whole body of the link". The link is the
// capsule of radius_mm around the axis; ‖R1‖ + ‖R2‖ is largest on it at the end-cap tips (L + 2 r_c), so a
// configured K_p must give K_p·L ≥ L + 2 r_c at the axis' shortest (prismatic joints at the end that
// shortens it; revolute joints at 0, clamped into their range). k_p = 0 derives the covering K_p per tick.
void eb_coverage(const Config& c, Rules& r) {
  JointVec q0 = JointVec::Zero();
  for (int j = 0; j < kJoints; ++j) {
    const JointSpec& js = c.robot.joints[static_cast<std::size_t>(j)];
    q0[j] = std::clamp(0.0, std::min(js.min, js.max), std::max(js.min, js.max));
  }
  for (int k = 0; k < c.capsules.count; ++k) {
    const auto& cap = c.capsules.capsules[static_cast<std::size_t>(k)];
    if (cap.shape != field::FieldShape::Ellipsoid || !(cap.k_p > 0.0)) continue;
    const double len = shortest_axis_length(c.robot, cap, q0);
    if (!(len > 0.0) || cap.k_p * len >= len + 2.0 * cap.radius - 1e-12) continue;
    const std::string key = "capsules.link[" + std::to_string(k) + "].k_p";
    const double need = std::ceil(field::ellipsoid_cover_k_p(len, cap.radius) * 1e4) / 1e4;
    auto mm = [](double m) { return format_number(std::round(m / kMm * 100.0) / 100.0); };
    r.error(key, r.value_of(key, echo_number(cap.k_p)),
            "capsule '" + std::string(cap.name.data()) + "' (shape = \"eb\"): D_min does not cover the link: K_p·L = " +
                mm(cap.k_p * len) + " mm < L + 2·radius_mm = " + mm(len + 2.0 * cap.radius) + " mm (L = " + mm(len) +
                " mm, its axis at the shortest); allowed: k_p ≥ " + format_number(need) +
                ", or k_p = 0 (derived: 1 + 2·radius_mm/L). Why: (3.39)'s K_p must make D_min cover the whole body "
                "of the link; an obstacle inside the link but outside D_min gets no force from (3.45)");
  }
}

void stop_times(const Config& c, Rules& r) {
  const double io_s = static_cast<double>(c.safety_io.category1_stop_ms) * 1e-3;
  const double sup_s = c.safety.supervisor.stop_timeout_s;
  if (io_s >= sup_s) return;
  r.error_at("safety_io.category1_stop_ms", "safety.stop_timeout_s",
          r.value_of("safety_io.category1_stop_ms", std::to_string(c.safety_io.category1_stop_ms)),
          "is shorter than the supervisor's stop timeout safety.stop_timeout_s = " + format_number(sup_s) +
              " s; allowed: ≥ " + format_number(sup_s * 1e3) +
              " ms. Why: the I/O node's drive-enable drop is the backstop behind a category-1 stop (decelerate, then "
              "cut power); shorter, it cuts the drives while the arm is still braking under control");
}

// The Falcon driver's packet plausibility bound must accept every grip motion the force limiter calls
// physical: otherwise an operator moving fast, but within haptic.max_device_speed_m_per_s, has packets
// dropped, two in a row are a lost device (Hold) — the driver and the limiter disagree on what is
// possible. 0 disables the driver's bound (nothing is dropped), which is consistent.
void falcon_plausibility(const Config& c, Rules& r) {
  const std::int64_t allowed = c.falcon.io.max_counts_per_ms;
  if (allowed <= 0) return;
  const double v = c.haptic.limits.max_device_speed_m_per_s;
  const std::int64_t need = falcon_min_counts_per_ms(v);
  if (allowed >= need) return;
  const double accepts = static_cast<double>(allowed - 1) / (kFalconMaxCountsPerMetre * kFalconPacketPeriodS);
  r.error_at("falcon.io.max_counts_per_ms", "haptic.max_device_speed_m_per_s",
             r.value_of("falcon.io.max_counts_per_ms", std::to_string(allowed)),
             "is below what the force limiter's haptic.max_device_speed_m_per_s = " + format_number(v) +
                 " m/s needs: a grip at that speed moves an encoder by up to " +
                 format_number(std::round(kFalconMaxCountsPerMetre * v * kFalconPacketPeriodS * 100.0) / 100.0) +
                 " counts per ms (" + format_number(kFalconMaxCountsPerMetre) +
                 " counts/m at the worst point of the ±40 mm workspace) + 1 count of quantisation = " +
                 std::to_string(need) + " counts/ms; allowed: max_counts_per_ms ≥ " + std::to_string(need) +
                 " (or 0 = off), or lower haptic.max_device_speed_m_per_s to ≤ " +
                 format_number(std::floor(accepts * 100.0) / 100.0) +
                 " m/s. Why: the driver drops a packet faster than its bound and two in a row are a lost device "
                 "(Hold), so an operator moving fast but physically plausibly would lose Teleop");
}

// Plausibility of units (warnings, never blocking): the classic mistake is a value written in the wrong unit,
// metres in a `_mm` key or radians in a `_deg` key. Each warning names the key, the value as written and the
// value to write if the other unit was meant.
struct PlausibleLength {
  const char* table;  // dotted; an array of tables is walked element by element
  const char* key;
  double min_mm;      // below this (and not 0) the value is implausible in mm
  double max_mm;      // ×1000 (read as metres) must land in [min_mm, max_mm] for the warning
  const char* what;
};
constexpr PlausibleLength kLengths[] = {
    {"capsules.link", "radius_mm", 5, 1000, "a capsule radius around a link"},
    {"robot.frames", "a_mm", 1, 10000, "a link length"},
    {"robot.frames", "b_mm", 1, 10000, "a link offset"},
    {"platform", "radius_mm", 1, 1000, "the platform's swept-sphere radius"},
    {"vf2", "er_fixed_mm", 1, 5000, "a field depth"},
    {"vf2", "k_er_mm", 1, 5000, "a field depth"},
    {"vf2", "er_min_mm", 1, 5000, "a field depth"},
    {"vf2", "er_max_mm", 1, 5000, "a field depth"},
    {"vf2", "self_er_mm", 1, 5000, "a field depth"},
    {"vf2", "platform_er_mm", 1, 5000, "a field depth"},
    {"workspace", "workspace_radius_mm", 5, 1000, "the haptic workspace radius"},
    {"hfsc", "path_width_mm", 1, 10000, "a path width"},
    {"operator_model", "radius_mm", 10, 10000, "a track radius"},
    {"operator_model", "width_mm", 1, 10000, "a track width"},
};

std::optional<double> number_node(const toml::node* n) {
  if (n == nullptr) return std::nullopt;
  if (const auto* f = n->as_floating_point()) return f->get();
  if (const auto* i = n->as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

void length_plausibility(Rules& r, const toml::table* root) {
  if (root == nullptr) return;
  for (const PlausibleLength& p : kLengths) {
    const toml::node* t = node_at(root, p.table);
    std::vector<std::string> tables;
    if (t != nullptr && t->is_array_of_tables())
      for (std::size_t i = 0; i < t->as_array()->size(); ++i) tables.push_back(std::string(p.table) + "[" + std::to_string(i) + "]");
    else if (t != nullptr && t->is_table())
      tables.emplace_back(p.table);
    for (const std::string& table : tables) {
      const std::string key = table + "." + p.key;
      const std::optional<double> v = number_node(node_at(root, key));
      if (!v || *v == 0.0 || std::abs(*v) >= p.min_mm) continue;
      const double as_m = std::abs(*v) * 1000.0;
      if (as_m < p.min_mm || as_m > p.max_mm) continue;
      r.warning(key, r.value_of(key, ""),
                "implausible for " + std::string(p.what) + " in mm (plausible: " + echo_number(p.min_mm) + " to " +
                    echo_number(p.max_mm) + " mm), plausible in metres; if metres were meant, write " + p.key + " = " +
                    echo_number(std::round(*v * 1000.0 * 1e6) / 1e6));
    }
  }
}

// A revolute joint whose whole range fits in ±2π as written in degrees is a few degrees wide: plausible in
// radians, not in degrees (the VM-6083's narrowest range, J5, is ±120°).
void angle_plausibility(const Config& c, Rules& r) {
  for (std::size_t j = 0; j < kJoints; ++j) {
    const JointSpec& a = c.robot.joints[j];
    if (a.type != JointType::Revolute) continue;
    const double lo = a.min / kDeg, hi = a.max / kDeg;  // as written, in degrees
    const double two_pi = 2.0 * kPi;
    if (!(hi > lo) || std::abs(lo) > two_pi + 1e-9 || std::abs(hi) > two_pi + 1e-9) continue;
    const std::string base = "robot.joints[" + std::to_string(j) + "].";
    if (!r.given(base + "max_deg")) continue;
    auto deg = [](double rad_as_written) { return echo_number(std::round(rad_as_written * 180.0 / kPi * 10.0) / 10.0); };
    r.warning(base + "max_deg", r.value_of(base + "max_deg", ""),
              "the range of J" + std::to_string(j + 1) + ", " + echo_number(lo) + " .. " + echo_number(hi) +
                  " deg, is only " + echo_number(std::round((hi - lo) * 100.0) / 100.0) +
                  "° wide: plausible in radians, not in degrees; if radians were meant, write min_deg = " + deg(lo) +
                  ", max_deg = " + deg(hi));
  }
}

void map_reach(const Config& c, const MapSummary& m, Rules& r) {
  if (const auto w = map_scale_warning(m, arm_reach_m(c.robot)))
    r.warning(c.map_file.file.empty() ? "map" : "map.file",
              c.map_file.file.empty() ? "" : r.value_of("map.file", ""), *w);
}

}  // namespace

double no_penetration_min_k_f(double k_att, double k_s, double er_min) {
  const double d_sat = 13.8 / k_s;                       // E_af·d_sat = K_att, (4.30)
  return k_s * k_att * d_sat * d_sat / (13.8 * er_min);  // (4.36) = 13.8·K_att/(K_s·Er_min)
}

double closed_loop_cycle_s(std::uint32_t baud, double response_time_s) {
  return wire_time_s(kClosedLoopExchangeBytes, baud) + response_time_s;
}

double arm_reach_m(const RobotModel& m) {
  // Triangle inequality over the chain: every frame moves the next origin by at most |a| + |b| (+ the
  // prismatic stroke where a joint drives b). Rotations add no length.
  double reach = 0.0;
  const int frames = std::min(m.end_effector_frame > 0 ? m.end_effector_frame : m.frame_count, kMaxFrames);
  for (int f = 0; f < frames; ++f) {
    const FrameSpec& s = m.frames[static_cast<std::size_t>(f)];
    reach += std::abs(s.a) + std::abs(s.b);
    if (s.slot == JointSlot::B && s.joint >= 0 && s.joint < kJoints) {
      const JointSpec& j = m.joints[static_cast<std::size_t>(s.joint)];
      reach += std::max(std::abs(j.min), std::abs(j.max));
    }
  }
  return reach;
}

std::optional<std::string> map_scale_warning(const MapSummary& m, double reach_m) {
  if (m.point_count == 0 || !(reach_m > 0.0)) return std::nullopt;
  const Vec3 far = m.bounds_min.cwiseAbs().cwiseMax(m.bounds_max.cwiseAbs());
  const double d = far.norm();  // the farthest corner of the map's bounds from the base
  if (d <= kMapFarReachFactor * reach_m) return std::nullopt;
  return "the map " + m.source + " reaches " + echo_number(std::round(d)) + " m from the robot base, " +
         echo_number(std::round(d / reach_m)) + " times the arm's reach (" +
         echo_number(std::round(reach_m * 100.0) / 100.0) + " m): imported in mm without --scale 0.001? "
         "(re-import it: vf2map import SCAN --scale 0.001 ...)";
}

void validate_against_map(const Config& c, const toml::table* root, const std::string& file, Diagnostics& diag,
                          const MapSummary& map) {
  Rules r(root, file, diag);
  map_rules(c, map, r);
  map_reach(c, map, r);
}

std::int64_t line_of_key(const toml::table* root, const std::string& dotted) {
  if (root == nullptr) return 0;
  const toml::node* n = node_at(root, dotted);
  return n != nullptr ? static_cast<std::int64_t>(n->source().begin.line) : 0;
}

void validate_config(const Config& c, const toml::table* root, const std::string& file, Diagnostics& diag,
                     const std::optional<MapSummary>& map) {
  Rules r(root, file, diag);
  no_penetration(c, r);
  stream_no_penetration(c, r);
  coverage_resolution(c, r);
  (void)check_haptic_passivity(c.haptic, c.workspace, diag, file);  // a warning, never blocking
  if (!diag.warnings.empty() && diag.warnings.back().key == "haptic.k_vir_N_per_m")
    diag.warnings.back().line = line_of_key(root, "haptic.k_vir_N_per_m");
  link_timing(c, r);
  if (map) {
    map_rules(c, *map, r);
    map_reach(c, *map, r);
  }
  joint_limits(c, r);
  length_plausibility(r, root);
  angle_plausibility(c, r);
  capsule_coverage(c, r);
  eb_coverage(c, r);
  stop_times(c, r);
  falcon_plausibility(c, r);
}

}  // namespace vf2::config
