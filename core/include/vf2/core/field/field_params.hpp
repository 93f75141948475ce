#pragma once
// Parameters of the VF² fields: the capsules bounding each link ([capsules]), the mobile platform
// ([platform]) and the gains and field depth ([vf2]). Plain data with defaults fitted to the thesis
// robot (Table 3.1 as read in core/README.md); fixed capacity, no allocation.
#include <array>
#include <cstdint>

#include "vf2/core/field/forces.hpp"
#include "vf2/core/field/geometry.hpp"
#include "vf2/core/types.hpp"

namespace vf2::field {

inline constexpr int kMaxCapsules = 16;
inline constexpr int kMaxSelfPairs = kMaxCapsules * (kMaxCapsules - 1) / 2;

enum class FieldShape : std::uint8_t {
  SweptSphere,  // SSB capsule, (3.47)–(3.53)
  Ellipsoid,    // EB, (3.37)–(3.46)
};

// One link's bounding volume: the axis runs from `local_a` in frame `frame_a` to `local_b` in frame
// `frame_b` (3.37)/(3.38); forces act on link `link` (the frame number whose Jacobian carries them).
struct CapsuleSpec {
  std::array<char, 24> name{};
  int frame_a = 0;
  Vec3 local_a = Vec3::Zero();
  int frame_b = 0;
  Vec3 local_b = Vec3::Zero();
  int link = 0;
  double radius = 0.05;          // r_c: D_min (m); for EB the radius D_min must cover
  FieldShape shape = FieldShape::SweptSphere;
  // EB only, K_p of (3.39): 0 = derived per tick as 1 + 2 r_c/L (D_min just covers the capsule of radius
  // r_c, field::ellipsoid_shape); else > 1 and K_p·L ≥ L + 2 r_c at the axis' shortest (the controller
  // and the configuration validator refuse less).
  double k_p = 0.0;
  bool environment = true;       // repelled by the point cloud
  bool platform = true;          // repelled by the platform
};

struct SelfPair {
  std::uint8_t a = 0;  // capsule indices; the force acts on the distal one (the larger index), (3.64)
  std::uint8_t b = 0;
};

struct CapsuleSet {
  std::array<CapsuleSpec, kMaxCapsules> capsules{};
  int count = 0;
  std::array<SelfPair, kMaxSelfPairs> pairs{};
  int pair_count = 0;
};

// Every pair of capsules at least `min_gap` indices apart (the default: 2, non-adjacent links).
void default_self_pairs(CapsuleSet& set, int min_gap = 2);

// The thesis robot: eight capsules (turret, shoulder, upper arm, elbow, forearm, wrist + flange, nozzle holder,
// nozzle tip), radii from the VM-6083's outline (Fig. 3.3) — see core/README-field.md.
[[nodiscard]] CapsuleSet thesis_capsules();

struct PlatformSpec {
  bool enabled = true;
  Box box{};           // the rectangular prism, base-frame coordinates
  double radius = 0.02;  // r_pf of (3.69)
};
// A 1.2 × 1.0 m platform deck 0.5 m deep whose top is the robot's base plane z = 0.
[[nodiscard]] PlatformSpec thesis_platform();

// The blast stream's field against restricted surfaces (issue 20; the thesis names surfaces the stream
// must avoid (§3.2) but gives them no field): the segment from the nozzle exit to the spot (the prismatic
// J7) is repelled by the restricted points only, with (3.53)'s sigmoid: d0 = distance − d_min,
// Er = d_max − d_min. The force acts on the end-effector link at the stream's closest point, so J7 (a
// shorter stream) and the arm both take it. A stream segment of zero radius: d_min is the keep-out
// distance itself.
struct StreamFieldParams {
  bool enabled = true;
  double d_min = 0.06;  // m, D_min of the stream (the force is K_f/2 at the middle of the field, K_f at d_min)
  double d_max = 0.16;  // m, D_max: no force beyond
  double k_f = 30.0;    // N
};

struct Vf2Params {
  AttractiveParams attractive{};
  double k_f = 30.0;           // N, environment (3.53)
  double k_f_self = 10.0;      // N, (3.66)
  double k_f_platform = 20.0;  // N, (3.71)
  ErParams er{};
  double self_er = 0.04;       // m, fixed field depth between links (3.66)
  double platform_er = 0.06;   // m, fixed field depth toward the platform (3.71)
  // N·s/m: damping of the approach speed inside a field, scaled by |f|/K_f (ours; 0 = the thesis's
  // undamped fields). See README-field.md "Field damping".
  double field_damping = 20.0;
  StreamFieldParams stream{};  // [stream_field]
};

}  // namespace vf2::field
