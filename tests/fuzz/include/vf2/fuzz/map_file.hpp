#pragma once
// Fuzz entry: the vf2 map-file loader (boards/common map_file.hpp, decode_map).
// Byte 0 bit 0 set: the rest is taken as the file and its header hash is recomputed first (so the fuzzer
// gets past the hash check into the field, size, bounds and point checks); clear: the rest is decoded as is.
// The only accepted failure is MapFormatError, whose offset lies within the file. An accepted map
// re-encodes (encode_map) to a file that decodes to the same points, bounds and parameters.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "vf2/board/map_file.hpp"
#include "vf2/fuzz/check.hpp"

namespace vf2::fuzz {

inline void fuzz_map_file(const std::uint8_t* data, std::size_t size) {
  namespace b = board;
  if (size == 0) return;
  std::string file(reinterpret_cast<const char*>(data + 1), size - 1);
  if ((data[0] & 1U) != 0 && file.size() >= b::kMapHeaderBytes) {
    const b::ContentHash h = b::compute_map_hash(file);
    for (std::size_t i = 0; i < h.size(); ++i) file[b::kMapHashedHeaderBytes + i] = static_cast<char>(h[i]);
  }
  b::MapFile map;
  try {
    map = b::decode_map(file, "fuzz.vf2map");
  } catch (const b::MapFormatError& e) {
    VF2_FUZZ_CHECK(e.offset() <= file.size());
    return;
  }
  VF2_FUZZ_CHECK(file.size() == b::kMapHeaderBytes + (b::kMapPointBytes + (map.version >= 2 ? b::kMapClassBytes : 0)) *
                                                         map.points.size());
  VF2_FUZZ_CHECK(map.classes.size() == map.points.size());
  const std::string again = b::encode_map(map.points, map.classes, map.params);
  const b::MapFile back = b::decode_map(again, "re-encoded");
  VF2_FUZZ_CHECK(back.points == map.points);
  VF2_FUZZ_CHECK(back.classes == map.classes);
  VF2_FUZZ_CHECK(back.bounds_min == map.bounds_min && back.bounds_max == map.bounds_max);
  VF2_FUZZ_CHECK(back.params.downsample_voxel_m == map.params.downsample_voxel_m &&
                 back.params.index_voxel_m == map.params.index_voxel_m);
}

}  // namespace vf2::fuzz
