#include "vf2/config/field_config.hpp"

#include <cmath>
#include <cstring>
#include <string>

namespace vf2::config {
namespace {
constexpr double kMm = kMmToM;

std::string name_of(const field::CapsuleSpec& c) { return std::string(c.name.data()); }
}  // namespace

field::CapsuleSet read_capsules(Section& s, const RobotModel& model) {
  const field::CapsuleSet thesis = field::thesis_capsules();
  const auto frames = static_cast<double>(model.frame_count);
  const auto min_gap = s.integer({"self_min_gap", "", "default self-collision pairs: every pair of capsules at least "
                                                      "this many apart in the list (3.64)"},
                                 2, Range{1, field::kMaxCapsules});
  field::CapsuleSet set;
  const std::size_t n = s.tables(
      {"link", "", "one bounding volume per link (SSB capsule (3.47) or EB ellipsoid (3.37))"},
      static_cast<std::size_t>(field::kMaxCapsules), [&](Section& t, std::size_t i) {
        field::CapsuleSpec c;
        const std::string name = t.string({"name", "", "capsule name (used by [[capsules.pair]])"},
                                          "capsule" + std::to_string(i));
        if (name.size() >= c.name.size())
          t.error("name", "at most " + std::to_string(c.name.size() - 1) + " characters", name);
        std::strncpy(c.name.data(), name.c_str(), c.name.size() - 1);
        c.frame_a = static_cast<int>(t.integer({"frame_a", "", "frame of the axis start (3.37)"}, std::nullopt,
                                               Range{0, frames}));
        c.local_a = t.vec3({"offset_a_mm", "mm", "axis start in frame_a"}, Vec3::Zero(), Range{-5000, 5000}) * kMm;
        c.frame_b = static_cast<int>(t.integer({"frame_b", "", "frame of the axis end (3.38)"}, std::nullopt,
                                               Range{0, frames}));
        c.local_b = t.vec3({"offset_b_mm", "mm", "axis end in frame_b"}, Vec3::Zero(), Range{-5000, 5000}) * kMm;
        c.link = static_cast<int>(t.integer({"link", "", "frame number whose Jacobian carries the forces (H_i)"},
                                            std::nullopt, Range{1, frames}));
        c.radius = t.number({"radius_mm", "mm", "r_c: radius of D_min (3.51)"}, std::nullopt,
                            Range{0.0, 1000.0, true, false}) * kMm;
        c.shape = t.choice({"shape", "", "ssb = swept-sphere capsule, eb = ellipsoid"}, {"ssb", "eb"}, 0) == 0
                      ? field::FieldShape::SweptSphere
                      : field::FieldShape::Ellipsoid;
        c.k_p = t.number({"k_p", "", "EB: K_p of (3.39), the D_min ellipsoid's size factor; 0 = derived per tick as "
                                     "1 + 2·radius_mm/L, the smallest D_min that covers the link (else > 1 and "
                                     "K_p·L ≥ L + 2·radius_mm)"},
                         0.0, Range{0.0, 10.0});
        if (c.k_p > 0.0 && c.k_p <= 1.0)
          t.error("k_p", "must be > 1 (3.39: D_min must be longer than its axis), or 0 = derived from radius_mm",
                  echo_number(c.k_p));
        c.environment = t.boolean({"environment", "", "repelled by the point cloud"}, true);
        c.platform = t.boolean({"platform", "", "repelled by the platform (3.69)"}, true);
        if (i < static_cast<std::size_t>(field::kMaxCapsules)) set.capsules[i] = c;
      });
  if (n == 0) {
    set = thesis;
  } else {
    set.count = static_cast<int>(n);
  }
  // Explicit pairs by name, or the default gap rule.
  std::size_t pairs = 0;
  const std::size_t np = s.tables(
      {"pair", "", "self-collision pairs (3.60)-(3.66); when absent: every pair self_min_gap apart"},
      static_cast<std::size_t>(field::kMaxSelfPairs), [&](Section& t, std::size_t i) {
        auto find = [&](const char* key, const std::string& name) -> int {
          for (int k = 0; k < set.count; ++k)
            if (name_of(set.capsules[static_cast<std::size_t>(k)]) == name) return k;
          if (t.present()) t.error(key, "names no capsule of [[capsules.link]]", "\"" + name + "\"");
          return -1;
        };
        const std::string a = t.string({"a", "", "capsule name"}, std::nullopt);
        const std::string b = t.string({"b", "", "capsule name"}, std::nullopt);
        const int ia = find("a", a), ib = find("b", b);
        if (ia >= 0 && ib >= 0) {
          if (ia == ib) t.error("b", "a capsule cannot be paired with itself", "\"" + b + "\"");
          else set.pairs[i] = field::SelfPair{static_cast<std::uint8_t>(ia), static_cast<std::uint8_t>(ib)};
        }
        ++pairs;
      });
  if (np == 0) field::default_self_pairs(set, static_cast<int>(min_gap));
  else set.pair_count = static_cast<int>(pairs);
  s.finish();
  return set;
}

field::PlatformSpec read_platform(Section& s) {
  const field::PlatformSpec thesis = field::thesis_platform();
  field::PlatformSpec p;
  p.enabled = s.boolean({"enabled", "", "repel the links from the platform (3.67)-(3.71)"}, true);
  const Vec3 lo = s.vec3({"min_mm", "mm", "platform box, lower corner in the base frame"},
                         (thesis.box.center - thesis.box.half) / kMm, Range{-1e5, 1e5});
  const Vec3 hi = s.vec3({"max_mm", "mm", "platform box, upper corner in the base frame"},
                         (thesis.box.center + thesis.box.half) / kMm, Range{-1e5, 1e5});
  p.radius = s.number({"radius_mm", "mm", "r_pf: swept-sphere radius around the box (3.69)"}, thesis.radius / kMm,
                      Range{0.0, 1000.0}) * kMm;
  for (int k = 0; k < 3; ++k)
    if (!(hi[k] >= lo[k])) {
      s.error("max_mm", "must be ≥ min_mm on every axis (axis " + std::string(1, "xyz"[k]) + ": " +
                            format_number(hi[k]) + " < " + format_number(lo[k]) + ")");
      break;
    }
  p.box.center = 0.5 * (lo + hi) * kMm;
  p.box.half = (0.5 * (hi - lo)).cwiseMax(Vec3::Zero()) * kMm;
  s.finish();
  return p;
}

Vf2Config read_vf2(Section& s) {
  const field::Vf2Params d{};
  Vf2Config c;
  auto& p = c.params;
  auto& a = p.attractive;
  a.k_att1 = s.number({"k_att1_n", "N", "K_att1: amplitude of the attractive force (3.28), also the haptic loop's (4.7)"}, d.attractive.k_att1,
                      Range{0.0, 1e4, true, false});
  a.k_att2 = s.number({"k_att2_nm", "N·m", "K_att2: amplitude of the attractive moment (3.29)"}, d.attractive.k_att2,
                      Range{0.0, 1e4});
  a.k_s = s.number({"k_s_per_m", "1/m", "K_s: slope of the attractive force's sigmoid (3.28), also the haptic loop's (4.7)"}, d.attractive.k_s,
                   Range{0.0, 1e5, true, false});
  a.k_s_held = s.number({"k_s_held_per_m", "1/m",
                         "K_s of (3.28) for the spot while Teleop holds it (orientation and stream-length modes, "
                         "(4.8)-(4.10)): steeper than k_s_per_m so the spot stays within a few mm while the nozzle turns"},
                        d.attractive.k_s_held, Range{0.0, 1e5, true, false});
  // Ours (issue #17): 0.5, not the core's thesis default 1. With two axis points pulling at K_att each
  // against the spot's K_att the spot lagged 69.7 mm during a 35° stylus turn (six-dof); at 0.5, 7.7 mm.
  a.axis_point_weight = s.number({"axis_point_weight", "",
                                  "K_att of the two axis points of the 6-DOF three-point target (4.17)-(4.19) as a "
                                  "fraction of k_att1_n (1 = the thesis's equal pulls; 0.5: the two together pull no "
                                  "harder than the spot)"},
                                 0.5, Range{0.0, 1.0, true, false});
  a.k_s_orient = s.number({"k_s_orient_per_rad", "1/rad", "K_s of the attractive moment's sigmoid (3.29)"},
                          d.attractive.k_s_orient, Range{0.0, 1e5, true, false});
  a.epsilon0 = s.number({"epsilon0", "", "ε0 of (3.28)/(3.29) and the haptic loop's (4.7)"}, d.attractive.epsilon0, Range{0.0, 1.0, true, true});
  p.k_f = s.number({"k_f_n", "N", "K_f: maximum repulsive force from the environment (3.53)"}, d.k_f,
                   Range{0.0, 1e5});
  p.k_f_self = s.number({"k_f_self_n", "N", "maximum repulsive force between links (3.66)"}, d.k_f_self,
                        Range{0.0, 1e5});
  p.k_f_platform = s.number({"k_f_platform_n", "N", "maximum repulsive force from the platform (3.71)"},
                            d.k_f_platform, Range{0.0, 1e5});
  const std::size_t mode = s.choice({"er_mode", "", "field depth Er: fixed, end-effector speed (3.54), joint "
                                                    "velocity (3.57)-(3.59) or approach_speed (ours: (3.54) with "
                                                    "each link's approach speed; does not pump energy)"},
                                    {"fixed", "speed", "joint_velocity", "approach_speed"}, 1);
  p.er.mode = static_cast<field::ErMode>(mode);
  p.er.er_fixed = s.number({"er_fixed_mm", "mm", "Er when er_mode = \"fixed\""}, d.er.er_fixed / kMm,
                           Range{0.0, 5000.0, true, false}) * kMm;
  p.er.k_er = s.number({"k_er_mm", "mm", "k_Er of (3.54)/(3.57): Er at the maximum speed"}, d.er.k_er / kMm,
                       Range{0.0, 5000.0}) * kMm;
  p.er.ve_max = s.number({"ve_max_mm_s", "mm/s", "Ve_max of (3.54)"}, d.er.ve_max / kMm,
                         Range{0.0, 1e5, true, false}) * kMm;
  p.er.er_min = s.number({"er_min_mm", "mm", "floor of Er (> 0: (3.53) divides by Er)"}, d.er.er_min / kMm,
                         Range{0.0, 5000.0, true, false}) * kMm;
  p.er.er_max = s.number({"er_max_mm", "mm", "ceiling of Er (bounds the search radius)"}, d.er.er_max / kMm,
                         Range{0.0, 5000.0, true, false}) * kMm;
  if (p.er.er_max < p.er.er_min)
    s.error("er_max_mm", "must be ≥ er_min_mm (" + format_number(p.er.er_min / kMm) + ")",
            format_number(p.er.er_max / kMm));
  p.er.er_rate = s.number({"er_rate_mm_s", "mm/s",
                           "approach_speed only: the fastest a capsule's force depth deepens toward its approach speed's "
                           "(3.54); it shallows at once (0: afresh every tick, the force then steps with the speed)"},
                          d.er.er_rate / kMm, Range{0.0, 1e6}) * kMm;
  p.self_er = s.number({"self_er_mm", "mm", "field depth between links (3.66)"}, d.self_er / kMm,
                       Range{0.0, 5000.0, true, false}) * kMm;
  p.platform_er = s.number({"platform_er_mm", "mm", "field depth toward the platform (3.71)"}, d.platform_er / kMm,
                           Range{0.0, 5000.0, true, false}) * kMm;
  const std::size_t nearest = s.choice({"nearest", "", "nearest-point query: ours (exact, bounded), thesis "
                                                       "(voxel index of §4.4.3), brute_force"},
                                       {"ours", "thesis", "brute_force"}, 0);
  c.nearest = static_cast<NearestMethod>(nearest);
  s.finish();
  return c;
}

RestrictedConfig read_restricted(Section& s) {
  const RestrictedConfig d{};
  RestrictedConfig c;
  c.stream.enabled = s.boolean({"stream_field", "", "the blast stream (nozzle exit → spot) is repelled by restricted points"}, d.stream.enabled);
  c.stream.d_min = s.number({"stream_d_min_mm", "mm", "D_min of the stream field: (3.53)'s d0 = distance − D_min"},
                            d.stream.d_min / kMm, Range{0.0, 2000.0}) * kMm;
  c.stream.d_max = s.number({"stream_d_max_mm", "mm", "D_max of the stream field: no force beyond (Er = D_max − D_min)"},
                            d.stream.d_max / kMm, Range{0.0, 2000.0, true, false}) * kMm;
  if (!(c.stream.d_max > c.stream.d_min))
    s.error("stream_d_max_mm", "must exceed stream_d_min_mm (" + format_number(c.stream.d_min / kMm) + ")",
            format_number(c.stream.d_max / kMm));
  c.stream.k_f = s.number({"stream_k_f_n", "N", "K_f of the stream field (3.53)"}, d.stream.k_f, Range{0.0, 1e5});
  c.interlock.enabled = s.boolean({"interlock", "", "the blast-valve interlock: the valve shuts while the stream is "
                                                    "within clearance_mm of a restricted point"},
                                  d.interlock.enabled);
  c.interlock.clearance = s.number({"clearance_mm", "mm", "restricted_clearance: the stream never this close with the valve open"},
                                   d.interlock.clearance / kMm, Range{0.0, 2000.0}) * kMm;
  c.interlock.hysteresis = s.number({"hysteresis_mm", "mm", "the valve opens again only at clearance_mm + this"},
                                    d.interlock.hysteresis / kMm, Range{0.0, 2000.0}) * kMm;
  c.interlock.stream_reach = s.number({"stream_reach_mm", "mm", "how far the jet is judged from the nozzle exit (at least "
                                                                "the stream length): a spot held in the air does not stop the sand"},
                                      d.interlock.stream_reach / kMm, Range{0.0, 5000.0}) * kMm;
  c.max_points = static_cast<std::size_t>(
      s.integer({"max_points", "", "capacity of the restricted map (fixed at init; a map with more restricted points is refused)"},
                static_cast<std::int64_t>(d.max_points), Range{1, 100'000'000}));
  s.finish();
  return c;
}

CoverageConfig read_coverage(Section& s) {
  const CoverageConfig d{};
  CoverageConfig c;
  c.enabled = s.boolean({"enabled", "", "accumulate the blast surface's dwell from the spot's footprint while the valve is open"},
                        d.enabled);
  c.spread = s.number({"spread_deg", "deg", "the jet's full cone angle: footprint radius = stream length × tan(spread/2)"},
                      d.spread / kDegToRad, Range{0.0, 170.0, true, true}) * kDegToRad;
  c.target_dwell = s.number({"target_dwell_s_per_m2", "s/m²", "blast time per square metre a voxel needs to count as blasted"},
                            d.target_dwell, Range{0.0, 1e6, true, false});
  c.voxel = s.number({"voxel_mm", "mm", "side of a coverage voxel (the blast points binned)"}, d.voxel / kMm, Range{2.0, 500.0}) * kMm;
  c.depth = s.number({"depth_mm", "mm", "the footprint's band along the stream around the spot (steel farther from the spot is not blasted)"},
                     d.depth / kMm, Range{0.0, 500.0, true, false}) * kMm;
  c.over_blast_factor = s.number({"over_blast_factor", "", "dwell above this multiple of the target = over-blasted"},
                                 d.over_blast_factor, Range{1.0, 1000.0, true, false});
  c.max_voxels = static_cast<std::size_t>(
      s.integer({"max_voxels", "", "capacity of the coverage voxels (a map whose blast points make more is refused)"},
                static_cast<std::int64_t>(d.max_voxels), Range{1, 50'000'000}));
  s.finish();
  return c;
}

field::MapConfig read_map(Section& s) {
  const field::MapConfig d{};
  field::MapConfig m;
  m.bounds_min = s.vec3({"bounds_min_mm", "mm", "lower corner of the voxel grid (base frame)"}, d.bounds_min / kMm,
                        Range{-1e6, 1e6}) * kMm;
  m.bounds_max = s.vec3({"bounds_max_mm", "mm", "upper corner of the voxel grid (base frame)"}, d.bounds_max / kMm,
                        Range{-1e6, 1e6}) * kMm;
  for (int k = 0; k < 3; ++k)
    if (!(m.bounds_max[k] > m.bounds_min[k])) {
      s.error("bounds_max_mm", "must exceed bounds_min_mm on every axis (axis " + std::string(1, "xyz"[k]) + ")");
      break;
    }
  m.voxel_size = s.number({"voxel_mm", "mm", "d_vx of (4.39): voxel edge"}, d.voxel_size / kMm,
                          Range{1.0, 10000.0}) * kMm;
  m.max_points = static_cast<std::size_t>(
      s.integer({"max_points", "", "capacity of the point cloud (fixed at init)"},
                static_cast<std::int64_t>(d.max_points), Range{1, 1'000'000'000}));
  m.max_voxels = static_cast<std::size_t>(
      s.integer({"max_voxels", "", "capacity of the dense voxel grid (nx·ny·nz)"},
                static_cast<std::int64_t>(d.max_voxels), Range{1, 1'000'000'000}));
  m.leaf_size = static_cast<std::uint32_t>(
      s.integer({"leaf_size", "", "points per leaf of the search hierarchy"}, d.leaf_size, Range{1, 256}));
  m.max_query_extent = s.number({"max_query_extent_mm", "mm", "largest capsule query extent (axis + 2·radius) the "
                                                              "visit bound is computed for"},
                                d.max_query_extent / kMm, Range{1.0, 1e5}) * kMm;
  if (m.bounds_max.allFinite() && m.bounds_min.allFinite() && m.voxel_size > 0.0) {
    const Vec3 e = (m.bounds_max - m.bounds_min) / m.voxel_size;
    const double cells = std::ceil(std::max(e.x(), 1.0)) * std::ceil(std::max(e.y(), 1.0)) * std::ceil(std::max(e.z(), 1.0));
    if (cells > static_cast<double>(m.max_voxels))
      s.error("max_voxels", "the bounds need " + format_number(cells) + " voxels of " + format_number(m.voxel_size / kMm) +
                                " mm; raise max_voxels or the voxel size",
              std::to_string(m.max_voxels));
  }
  s.finish();
  return m;
}

}  // namespace vf2::config
