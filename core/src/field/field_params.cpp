#include "vf2/core/field/field_params.hpp"

#include <cstring>

namespace vf2::field {
namespace {
CapsuleSpec capsule(const char* name, int fa, const Vec3& la, int fb, const Vec3& lb, int link, double r) {
  CapsuleSpec c;
  std::strncpy(c.name.data(), name, c.name.size() - 1);
  c.frame_a = fa;
  c.local_a = la;
  c.frame_b = fb;
  c.local_b = lb;
  c.link = link;
  c.radius = r;
  return c;
}
}  // namespace

void default_self_pairs(CapsuleSet& set, int min_gap) {
  set.pair_count = 0;
  for (int i = 0; i < set.count; ++i)
    for (int j = i + min_gap; j < set.count; ++j)
      set.pairs[static_cast<std::size_t>(set.pair_count++)] =
          SelfPair{static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(j)};
}

CapsuleSet thesis_capsules() {
  CapsuleSet s;
  const Vec3 o = Vec3::Zero();
  int n = 0;
  auto add = [&](const CapsuleSpec& c) { s.capsules[static_cast<std::size_t>(n++)] = c; };
  add(capsule("turret", 1, o, 2, o, 3, 0.12));        // J1 column, 290 → 475 mm
  add(capsule("shoulder", 2, o, 3, o, 3, 0.12));      // J2 housing: 180 mm forward to the J2 axis
  add(capsule("upper_arm", 4, o, 5, o, 5, 0.07));     // 385 mm, offset 170 mm beside the J1 axis
  add(capsule("elbow", 5, o, 6, o, 6, 0.07));         // J3 housing across to the arm axis
  add(capsule("forearm", 7, o, 9, o, 8, 0.07));       // 116 + 329 mm to the wrist centre
  add(capsule("wrist", 9, o, 11, o, 11, 0.065));      // J5/J6 + flange + nozzle holder (182 mm)
  add(capsule("nozzle", 11, o, 12, o, 12, 0.045));    // 267 mm nozzle body
  add(capsule("nozzle_tip", 12, o, 12, Vec3(0, 0, 0.097), 12, 0.03));  // 97 mm exit beyond frame 12
  s.count = n;
  s.capsules[0].platform = false;  // the turret stands on the platform by design
  default_self_pairs(s, 2);
  return s;
}

PlatformSpec thesis_platform() {
  PlatformSpec p;
  p.box.center = Vec3(0.0, 0.0, -0.25);
  p.box.half = Vec3(0.6, 0.5, 0.25);
  p.radius = 0.02;
  return p;
}

}  // namespace vf2::field
