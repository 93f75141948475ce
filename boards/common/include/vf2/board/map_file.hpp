#pragma once
// The vf2 map file: the obstacle point cloud of the scene, registered in the robot base frame.
//
// Byte layout (every multi-byte field little-endian; README.md has the table):
//   0  magic "VF2MAP\x1a\n" (8)        32 bounds min x,y,z  float32 ×3
//   8  version u32 = 2                 44 bounds max x,y,z  float32 ×3
//  12  endianness marker u32 0x0A0B0C0D 56 downsample voxel edge float32 [m], 0 = not downsampled
//  16  header size u32 = 96            60 index voxel edge float32 [m] (> 0; thesis: 100 mm)
//  20  flags u32 = 0 (reserved)        64 content hash: BLAKE2b-256 of bytes [0, 64) ‖ the points
//  24  point count u64                 96 points: float32 x, y, z per point (12 bytes), metres
//  96 + 12·count: classes, one byte per point in point order (field::MaterialClass: 0 unknown, 1 blast,
//                 2 structure, 3 restricted) — version 2; the hash covers them (it covers every byte from 96 on)
// Version 1 files (no class bytes, 96 + 12·count bytes) are still read: every point is `unknown` (the
// file says nothing about material, and `unknown` is what the controller treats as a plain obstacle —
// never restricted, never work to blast). The writer always writes version 2.
// The loader is strict: every field is checked, the file size must be exactly 96 + 13·count (v1: 12·count), the hash
// must match, every point must be finite and inside the stated bounds, and the stated bounds must be
// the points' exact bounds. Any violation throws MapFormatError naming the byte offset and what was
// expected; nothing is ever half-loaded.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vf2/board/content_hash.hpp"
#include "vf2/core/field/material.hpp"
#include "vf2/core/types.hpp"

namespace vf2::board {

inline constexpr char kMapMagic[8] = {'V', 'F', '2', 'M', 'A', 'P', '\x1a', '\n'};
inline constexpr std::uint32_t kMapVersion = 2;         // written; 1 and 2 are read
inline constexpr std::uint32_t kMapVersionNoClasses = 1;
inline constexpr std::uint32_t kMapEndianMarker = 0x0A0B0C0Du;
inline constexpr std::size_t kMapHeaderBytes = 96;
inline constexpr std::size_t kMapHashedHeaderBytes = 64;  // the header bytes covered by the hash
inline constexpr std::size_t kMapPointBytes = 12;
inline constexpr std::size_t kMapClassBytes = 1;          // per point, version 2
inline constexpr float kDefaultIndexVoxel_m = 0.1f;       // thesis: 100 mm voxels (4.37–4.39)

struct MapParams {
  float downsample_voxel_m = 0.0f;  // the voxel edge used when the map was downsampled; 0 = not
  float index_voxel_m = kDefaultIndexVoxel_m;
};

struct MapFile {
  std::vector<MapPoint> points;
  std::vector<field::MaterialClass> classes;  // one per point (a version-1 file: all Unknown)
  std::uint32_t version = kMapVersion;        // as read
  MapPoint bounds_min = MapPoint::Zero();  // all zero for an empty map
  MapPoint bounds_max = MapPoint::Zero();
  MapParams params;
  ContentHash hash{};
};

class MapFormatError : public std::runtime_error {
 public:
  MapFormatError(const std::string& source, std::uint64_t offset, const std::string& what);
  [[nodiscard]] std::uint64_t offset() const { return offset_; }
 private:
  std::uint64_t offset_;
};

// Encodes points into the map file bytes (computes bounds and hash). Throws std::invalid_argument on a
// non-finite point or invalid parameters: the writer never produces a file the loader would refuse.
// Without classes every point is written `unknown`.
[[nodiscard]] std::string encode_map(const std::vector<MapPoint>& points, const MapParams& params);
// `classes` must have one entry per point (std::invalid_argument otherwise).
[[nodiscard]] std::string encode_map(const std::vector<MapPoint>& points, const std::vector<field::MaterialClass>& classes,
                                     const MapParams& params);
// Strict decoding; `source` names the file in messages.
[[nodiscard]] MapFile decode_map(std::string_view bytes, const std::string& source);
// The hash the header should carry for these file bytes (BLAKE2b-256 of [0,64) ‖ [96,end)).
// Requires bytes.size() >= kMapHeaderBytes.
[[nodiscard]] ContentHash compute_map_hash(std::string_view file_bytes);

// File helpers: read the whole file and decode it; write atomically (temporary file, fsync, rename).
[[nodiscard]] MapFile read_map_file(const std::string& path);
void write_map_file(const std::string& path, const std::vector<MapPoint>& points, const MapParams& params);
void write_map_file(const std::string& path, const std::vector<MapPoint>& points,
                    const std::vector<field::MaterialClass>& classes, const MapParams& params);

// The points of one class, in map order (init time: builds the restricted map, field::OccupancyMap).
[[nodiscard]] std::vector<MapPoint> points_of_class(const MapFile& map, field::MaterialClass c);
// Points per class, indexed by the class byte.
[[nodiscard]] std::array<std::size_t, field::kMaterialClassCount> class_counts(const std::vector<field::MaterialClass>& classes);

}  // namespace vf2::board
