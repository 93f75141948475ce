#pragma once
// Fuzz entry: the PCD / PLY / XYZ importers (boards/common point_import.hpp).
// Byte 0 selects the importer (bits 0–1: PCD, PLY, XYZ, and 3 = import_cloud with PCD) and the scale
// (bit 2: 0.001, i.e. millimetres); the rest is the file. The only accepted failure is ImportError (the
// documented one); anything else escaping — std::length_error, bad_alloc, out_of_range — is a finding.
// An imported cloud holds finite points only; a small cloud also goes through voxel downsampling (its
// documented failure, std::invalid_argument for coordinates beyond ±2^40 voxels, is accepted).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "vf2/board/point_import.hpp"
#include "vf2/fuzz/check.hpp"

namespace vf2::fuzz {

inline void fuzz_point_import(const std::uint8_t* data, std::size_t size) {
  namespace b = board;
  if (size == 0) return;
  const std::uint8_t sel = data[0];
  const std::string_view file(reinterpret_cast<const char*>(data + 1), size - 1);
  const double scale = (sel & 4U) != 0 ? 0.001 : 1.0;
  b::ImportedCloud cloud;
  try {
    switch (sel & 3U) {
      case 0: cloud = b::import_pcd(file, "fuzz.pcd", scale); break;
      case 1: cloud = b::import_ply(file, "fuzz.ply", scale); break;
      case 2: cloud = b::import_xyz(file, "fuzz.xyz", scale); break;
      default: cloud = b::import_cloud(file, b::CloudFormat::Pcd, "fuzz.pcd", scale); break;
    }
  } catch (const b::ImportError& e) {
    VF2_FUZZ_CHECK(std::string_view(e.what()).find("fuzz.") != std::string_view::npos);  // names the file
    return;
  }
  for (const auto& p : cloud.points) VF2_FUZZ_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
  VF2_FUZZ_CHECK(!cloud.encoding.empty());
  if (!cloud.points.empty() && cloud.points.size() <= 4096) {
    try {
      const auto down = b::voxel_downsample(cloud.points, 0.05);
      VF2_FUZZ_CHECK(!down.empty() && down.size() <= cloud.points.size());
    } catch (const std::invalid_argument&) {
      // coordinates beyond the voxel grid's ±2^40 range: documented refusal
    }
  }
}

}  // namespace vf2::fuzz
