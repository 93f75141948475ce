#pragma once
// Surface material classes of the map (§3.2, Fig. 3.2: the laser range classifier tells rusty and
// painted steel to blast from surfaces the sandblasting stream must avoid, e.g. plywood).
//
// Kept beside the points, never inside them: MapPoint and the nearest query's memory layout stay as they
// are (a map file stores one class byte per point after the points; the restricted points are copied into
// a second OccupancyMap at load, core/README-field.md "Restricted surfaces").
#include <cstdint>
#include <optional>
#include <string_view>

namespace vf2::field {

enum class MaterialClass : std::uint8_t {
  Unknown = 0,     // not classified (a version-1 map file, a scan without labels): an obstacle, nothing more
  Blast = 1,       // rust, paint: the work; the arm keeps off it, the stream is meant to hit it
  Structure = 2,   // steel the arm must not hit; the stream may hit it incidentally
  Restricted = 3,  // the stream must never hit it (plywood, cable trays, sealed joints)
};
inline constexpr std::uint8_t kMaterialClassCount = 4;

[[nodiscard]] constexpr const char* to_string(MaterialClass c) {
  switch (c) {
    case MaterialClass::Unknown: return "unknown";
    case MaterialClass::Blast: return "blast";
    case MaterialClass::Structure: return "structure";
    case MaterialClass::Restricted: return "restricted";
  }
  return "?";
}

// "unknown", "blast", "structure", "restricted" → the class; anything else → nullopt.
[[nodiscard]] constexpr std::optional<MaterialClass> material_class_from_name(std::string_view s) {
  for (std::uint8_t i = 0; i < kMaterialClassCount; ++i)
    if (s == to_string(static_cast<MaterialClass>(i))) return static_cast<MaterialClass>(i);
  return std::nullopt;
}

// The class byte of the map file (0..3) → the class; any other byte → nullopt.
[[nodiscard]] constexpr std::optional<MaterialClass> material_class_from_byte(std::uint8_t b) {
  if (b < kMaterialClassCount) return static_cast<MaterialClass>(b);
  return std::nullopt;
}

// When points of several classes merge into one (voxel downsampling), the class kept: restricted wins
// over everything (a restricted surface must never vanish by averaging), then blast, then structure, then
// unknown (a voxel with any surface to blast is counted as work).
[[nodiscard]] constexpr int material_priority(MaterialClass c) {
  switch (c) {
    case MaterialClass::Restricted: return 3;
    case MaterialClass::Blast: return 2;
    case MaterialClass::Structure: return 1;
    case MaterialClass::Unknown: return 0;
  }
  return 0;
}

}  // namespace vf2::field
