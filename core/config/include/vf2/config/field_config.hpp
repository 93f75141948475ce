#pragma once
// [capsules], [platform], [vf2] and [map]: the VF² fields' geometry, gains, field depth and the
// obstacle map's capacities. Thesis units at the edge (labelled _mm, _deg), SI inside.
//
//   [capsules]                 self_min_gap = 2            # default pairs: capsules ≥ 2 apart
//   [[capsules.link]]          name, frame_a, offset_a_mm, frame_b, offset_b_mm, link, radius_mm,
//                              shape = "ssb" | "eb", k_p, environment, platform
//   [[capsules.pair]]          a = "<name>", b = "<name>"  # if any is given, only these pairs
//   [platform]                 enabled, min_mm, max_mm, radius_mm
//   [vf2]                      gains, Er mode and limits, nearest-point method
//   [map]                      bounds_min_mm, bounds_max_mm, voxel_mm, max_points, max_voxels, ...
//   [restricted]               the blast stream against restricted surfaces (issue 20): the stream field
//                              (stream_d_min_mm, stream_d_max_mm, stream_k_f_n), the blast-valve interlock
//                              (interlock, clearance_mm, hysteresis_mm) and the restricted map's capacity
//   [coverage]                 blasting coverage of the `blast` surface (issue 20): enabled, spread_deg,
//                              target_dwell_s_per_m2, voxel_mm, depth_mm, over_blast_factor, max_voxels
//
// An absent section (or an absent [[capsules.link]] array) gives the thesis defaults
// (field::thesis_capsules(), thesis_platform(), Vf2Params{}, MapConfig{}).
#include "vf2/config/reader.hpp"
#include "vf2/core/blast_interlock.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/coverage.hpp"
#include "vf2/core/field/field_params.hpp"
#include "vf2/core/field/occupancy_map.hpp"

namespace vf2::config {

[[nodiscard]] field::CapsuleSet read_capsules(Section& s, const RobotModel& model);
[[nodiscard]] field::PlatformSpec read_platform(Section& s);
struct Vf2Config {
  field::Vf2Params params{};
  NearestMethod nearest = NearestMethod::Ours;
};
[[nodiscard]] Vf2Config read_vf2(Section& s);
[[nodiscard]] field::MapConfig read_map(Section& s);

struct RestrictedConfig {
  field::StreamFieldParams stream{};
  BlastInterlockConfig interlock{};
  std::size_t max_points = 20'000;  // capacity of the restricted map (a second OccupancyMap on [map]'s grid)
};
[[nodiscard]] RestrictedConfig read_restricted(Section& s);
// [coverage] → CoverageConfig (its max_stream_length is the model's J7 maximum, set by the caller).
[[nodiscard]] CoverageConfig read_coverage(Section& s);

}  // namespace vf2::config
