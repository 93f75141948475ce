#pragma once
// Point-cloud importers (PCD, PLY, XYZ/CSV) and the processing a scan needs before it becomes a map:
// registration in the robot base frame, cropping, voxel downsampling.
//
// Every importer is strict and says where: "scan.pcd: line 4: ..." for text, "scan.pcd: byte 812: ..."
// for binary data. An error throws ImportError and returns nothing (no half-imported cloud).
// Non-finite points (NaN is how organised PCD clouds and many scanners mark "no return") are dropped and
// counted, never imported.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vf2/core/types.hpp"

namespace vf2::board {

class ImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CloudFormat : std::uint8_t { Pcd, Ply, Xyz };
[[nodiscard]] const char* to_string(CloudFormat f);
// From the file name: .pcd, .ply, .xyz/.txt/.csv (case-insensitive); nullopt otherwise.
[[nodiscard]] std::optional<CloudFormat> format_from_path(const std::string& path);

struct ImportedCloud {
  std::vector<MapPoint> points;       // as read (file units scaled by `scale`), finite only
  std::size_t dropped_non_finite = 0;
  std::string encoding;               // e.g. "PCD binary_compressed", "PLY ascii", "XYZ (comma separated)"
};

// `source` names the file in messages; `scale` converts file units to metres (0.001 for millimetres).
[[nodiscard]] ImportedCloud import_pcd(std::string_view bytes, const std::string& source, double scale = 1.0);
[[nodiscard]] ImportedCloud import_ply(std::string_view bytes, const std::string& source, double scale = 1.0);
[[nodiscard]] ImportedCloud import_xyz(std::string_view bytes, const std::string& source, double scale = 1.0);
[[nodiscard]] ImportedCloud import_cloud(std::string_view bytes, CloudFormat format, const std::string& source,
                                         double scale = 1.0);

// --- processing (applied in this order by vf2map import: transform → crop → downsample) -----------

// Registration of the scan in the robot base frame: p_base = R · p_scan + t, with
// R = Rz(yaw) · Ry(pitch) · Rx(roll) (roll about x first, then pitch about y, then yaw about z, all
// about the fixed scan axes).
struct RigidTransform {
  Vec3 translation_m = Vec3::Zero();
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  [[nodiscard]] Pose pose() const;
};
void transform_points(std::vector<MapPoint>& points, const Pose& base_from_scan);

struct CropBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
};
// Keep points inside the box (bounds inclusive); returns how many were removed. Order is preserved.
std::size_t crop_to_box(std::vector<MapPoint>& points, const CropBox& box);
// Keep points with ‖p − centre‖ ≤ radius (the robot's reach around its base); returns how many were removed.
std::size_t crop_to_reach(std::vector<MapPoint>& points, const Vec3& centre, double radius_m);

// Deterministic voxel downsampling: the grid is anchored at the base-frame origin (voxel index
// floor(p / edge) per axis), each occupied voxel yields the centroid of its points (summed in double, in
// input order), and the output is sorted by voxel index (z, then y, then x). Same input → same bytes.
// Throws std::invalid_argument if edge <= 0 or a coordinate / edge exceeds ±2^40 voxels.
[[nodiscard]] std::vector<MapPoint> voxel_downsample(const std::vector<MapPoint>& points, double edge_m);

// Statistics of a cloud for `vf2map info`.
struct CloudStats {
  std::size_t count = 0;
  MapPoint min = MapPoint::Zero();
  MapPoint max = MapPoint::Zero();
  double box_volume_m3 = 0.0;            // volume of the bounding box
  double points_per_m3 = 0.0;            // count / box volume (0 for a degenerate box)
  std::size_t occupied_voxels = 0;       // at `voxel_edge_m`
  double mean_points_per_voxel = 0.0;
  std::size_t max_points_per_voxel = 0;  // what bounds a voxel-index query (thesis 4.37–4.39)
};
[[nodiscard]] CloudStats cloud_stats(const std::vector<MapPoint>& points, double voxel_edge_m);

}  // namespace vf2::board
