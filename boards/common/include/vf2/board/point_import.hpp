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

#include "vf2/core/field/material.hpp"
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
  // The per-point scalar asked for with `attribute` (a PCD field / PLY vertex property, e.g. "label",
  // "class", "intensity"): one value per kept point, in point order, and that point's index in the file
  // (for messages that name it). Empty when no attribute was asked for.
  std::string attribute_name;
  std::vector<double> attribute;
  std::vector<std::uint64_t> file_index;
};

// `source` names the file in messages; `scale` converts file units to metres (0.001 for millimetres);
// `attribute` (optional) names one more scalar field to read per point (COUNT 1, any type): missing,
// it is an error that lists the fields the file has.
[[nodiscard]] ImportedCloud import_pcd(std::string_view bytes, const std::string& source, double scale = 1.0,
                                       const std::string& attribute = {});
[[nodiscard]] ImportedCloud import_ply(std::string_view bytes, const std::string& source, double scale = 1.0,
                                       const std::string& attribute = {});
// XYZ/CSV has no named fields: an `attribute` is refused (ImportError).
[[nodiscard]] ImportedCloud import_xyz(std::string_view bytes, const std::string& source, double scale = 1.0);
[[nodiscard]] ImportedCloud import_cloud(std::string_view bytes, CloudFormat format, const std::string& source,
                                         double scale = 1.0, const std::string& attribute = {});

// --- material classes (field::MaterialClass) from the attribute ------------------------------------
// Label values → classes: `label_map` pairs (value, class); the default (empty) map is the vf2 class
// byte itself: 0 unknown, 1 blast, 2 structure, 3 restricted. A value not in the map (or not an
// integer) throws ImportError naming the file, the field, the point's index in the file and the value.
struct LabelMapping {
  double value = 0.0;
  field::MaterialClass cls = field::MaterialClass::Unknown;
};
[[nodiscard]] std::vector<field::MaterialClass> classes_from_labels(const ImportedCloud& cloud, const std::string& source,
                                                                    const std::vector<LabelMapping>& label_map);
// Intensity thresholds → classes (the thesis's classifier works on intensity): each band [lo, hi) gives
// its class, the first band that contains the value wins, a value in no band is `unknown`. Bands with
// lo ≥ hi or non-finite bounds throw std::invalid_argument.
struct IntensityBand {
  double lo = 0.0;
  double hi = 0.0;
  field::MaterialClass cls = field::MaterialClass::Unknown;
};
[[nodiscard]] std::vector<field::MaterialClass> classes_from_intensity(const ImportedCloud& cloud,
                                                                       const std::vector<IntensityBand>& bands);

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
// Classes travel with their points through crop and downsample: the overloads below keep `classes`
// (one per point, or empty = none) parallel to `points`.

struct CropBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
};
// Keep points inside the box (bounds inclusive); returns how many were removed. Order is preserved.
std::size_t crop_to_box(std::vector<MapPoint>& points, const CropBox& box);
std::size_t crop_to_box(std::vector<MapPoint>& points, std::vector<field::MaterialClass>& classes, const CropBox& box);
// Keep points with ‖p − centre‖ ≤ radius (the robot's reach around its base); returns how many were removed.
std::size_t crop_to_reach(std::vector<MapPoint>& points, const Vec3& centre, double radius_m);
std::size_t crop_to_reach(std::vector<MapPoint>& points, std::vector<field::MaterialClass>& classes, const Vec3& centre,
                          double radius_m);

// Deterministic voxel downsampling: the grid is anchored at the base-frame origin (voxel index
// floor(p / edge) per axis), each occupied voxel yields the centroid of its points (summed in double, in
// input order), and the output is sorted by voxel index (z, then y, then x). Same input → same bytes.
// Throws std::invalid_argument if edge <= 0 or a coordinate / edge exceeds ±2^40 voxels.
[[nodiscard]] std::vector<MapPoint> voxel_downsample(const std::vector<MapPoint>& points, double edge_m);
// The same, and each voxel's class: the highest field::material_priority among its points (restricted
// never vanishes into a steel voxel). `classes` in: one per point; out: one per output point.
[[nodiscard]] std::vector<MapPoint> voxel_downsample(const std::vector<MapPoint>& points,
                                                     std::vector<field::MaterialClass>& classes, double edge_m);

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
