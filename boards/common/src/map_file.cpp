#include "vf2/board/map_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "vf2/board/file_system.hpp"

namespace vf2::board {

MapFormatError::MapFormatError(const std::string& source, std::uint64_t offset, const std::string& what)
    : std::runtime_error(source + ": byte " + std::to_string(offset) + ": " + what), offset_(offset) {}

namespace {

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put_f32(std::string& out, float v) { put_u32(out, std::bit_cast<std::uint32_t>(v)); }

std::uint32_t get_u32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}
std::uint64_t get_u64(std::string_view b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}
float get_f32(std::string_view b, std::size_t at) { return std::bit_cast<float>(get_u32(b, at)); }

std::string hex32(std::uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}
std::string show_float(float v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}
std::string show_bytes(std::string_view b) {
  std::string out;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i) out += ' ';
    const auto c = static_cast<unsigned char>(b[i]);
    out += to_hex(&c, 1);
  }
  return out;
}

void check_params(const MapParams& p) {
  if (!std::isfinite(p.downsample_voxel_m) || p.downsample_voxel_m < 0.0f)
    throw std::invalid_argument("map downsample voxel edge must be finite and >= 0 m");
  if (!std::isfinite(p.index_voxel_m) || p.index_voxel_m <= 0.0f)
    throw std::invalid_argument("map index voxel edge must be finite and > 0 m");
}

constexpr const char* kAxis[3] = {"x", "y", "z"};

}  // namespace

ContentHash compute_map_hash(std::string_view file_bytes) {
  return blake2b_256(file_bytes.substr(0, kMapHashedHeaderBytes), file_bytes.substr(kMapHeaderBytes));
}

std::string encode_map(const std::vector<MapPoint>& points, const MapParams& params) {
  return encode_map(points, std::vector<field::MaterialClass>(points.size(), field::MaterialClass::Unknown), params);
}

std::string encode_map(const std::vector<MapPoint>& points, const std::vector<field::MaterialClass>& classes,
                       const MapParams& params) {
  check_params(params);
  if (classes.size() != points.size())
    throw std::invalid_argument("map classes: " + std::to_string(classes.size()) + " classes for " +
                                std::to_string(points.size()) + " points (one per point needed)");
  for (std::size_t i = 0; i < classes.size(); ++i)
    if (!field::material_class_from_byte(static_cast<std::uint8_t>(classes[i])))
      throw std::invalid_argument("map point " + std::to_string(i) + " has class byte " +
                                  std::to_string(static_cast<unsigned>(classes[i])) + ", expected 0..3");
  MapPoint lo = MapPoint::Zero();
  MapPoint hi = MapPoint::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const MapPoint& p = points[i];
    if (!p.allFinite()) throw std::invalid_argument("map point " + std::to_string(i) + " is not finite");
    if (i == 0) {
      lo = p;
      hi = p;
    } else {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  std::string out;
  out.reserve(kMapHeaderBytes + (kMapPointBytes + kMapClassBytes) * points.size());
  out.append(kMapMagic, sizeof kMapMagic);
  put_u32(out, kMapVersion);
  put_u32(out, kMapEndianMarker);
  put_u32(out, static_cast<std::uint32_t>(kMapHeaderBytes));
  put_u32(out, 0);  // flags
  put_u64(out, points.size());
  for (int a = 0; a < 3; ++a) put_f32(out, lo[a]);
  for (int a = 0; a < 3; ++a) put_f32(out, hi[a]);
  put_f32(out, params.downsample_voxel_m);
  put_f32(out, params.index_voxel_m);
  out.append(kHashBytes, '\0');  // hash placeholder, filled below
  for (const MapPoint& p : points)
    for (int a = 0; a < 3; ++a) put_f32(out, p[a]);
  for (const field::MaterialClass c : classes) out.push_back(static_cast<char>(c));
  const ContentHash h = compute_map_hash(out);
  std::memcpy(out.data() + kMapHashedHeaderBytes, h.data(), h.size());
  return out;
}

MapFile decode_map(std::string_view b, const std::string& source) {
  auto fail = [&](std::uint64_t at, const std::string& what) -> MapFormatError { return {source, at, what}; };
  if (b.size() < kMapHeaderBytes)
    throw fail(b.size(), "truncated header: the file has " + std::to_string(b.size()) + " bytes, the header needs " +
                             std::to_string(kMapHeaderBytes));
  if (std::memcmp(b.data(), kMapMagic, sizeof kMapMagic) != 0)
    throw fail(0, "bad magic: expected 56 46 32 4d 41 50 1a 0a (\"VF2MAP\\x1a\\n\"), found " + show_bytes(b.substr(0, 8)) +
                      " — not a vf2 map file");
  const std::uint32_t version = get_u32(b, 8);
  if (version != kMapVersion && version != kMapVersionNoClasses)
    throw fail(8, "unsupported version " + std::to_string(version) + ": this build reads versions " +
                      std::to_string(kMapVersionNoClasses) + " and " + std::to_string(kMapVersion));
  const std::size_t per_point = kMapPointBytes + (version >= 2 ? kMapClassBytes : 0);
  const std::uint32_t marker = get_u32(b, 12);
  if (marker != kMapEndianMarker) {
    if (marker == 0x0D0C0B0Au) throw fail(12, "endianness marker is byte-swapped: the file was written big-endian");
    throw fail(12, "bad endianness marker " + hex32(marker) + ", expected " + hex32(kMapEndianMarker));
  }
  const std::uint32_t header_size = get_u32(b, 16);
  if (header_size != kMapHeaderBytes)
    throw fail(16, "header size " + std::to_string(header_size) + ", expected " + std::to_string(kMapHeaderBytes));
  const std::uint32_t flags = get_u32(b, 20);
  if (flags != 0)
    throw fail(20, "flags " + hex32(flags) + ": no flags are defined in version " + std::to_string(version) + ", expected 0");
  const std::uint64_t count = get_u64(b, 24);
  const std::uint64_t payload = b.size() - kMapHeaderBytes;
  if (count > payload / per_point || payload != count * per_point) {
    // Compare without multiplying a hostile count (it could overflow).
    const bool too_many = count > payload / per_point;
    throw fail(24, "point count " + std::to_string(count) + " needs " +
                       (too_many && count > std::numeric_limits<std::uint64_t>::max() / per_point
                            ? std::string("more than 2^64")
                            : std::to_string(count * per_point)) +
                       " bytes of points" + (version >= 2 ? " and classes (13 per point)" : "") + ", the file has " +
                       std::to_string(payload) + " after the header" + (too_many ? " (truncated?)" : " (trailing bytes?)"));
  }
  MapFile m;
  for (int a = 0; a < 3; ++a) {
    m.bounds_min[a] = get_f32(b, 32 + 4 * static_cast<std::size_t>(a));
    m.bounds_max[a] = get_f32(b, 44 + 4 * static_cast<std::size_t>(a));
  }
  for (std::size_t a = 0; a < 3; ++a) {
    if (!std::isfinite(m.bounds_min[static_cast<int>(a)]))
      throw fail(32 + 4 * a, std::string("bounds min ") + kAxis[a] + " is not finite");
    if (!std::isfinite(m.bounds_max[static_cast<int>(a)]))
      throw fail(44 + 4 * a, std::string("bounds max ") + kAxis[a] + " is not finite");
    if (m.bounds_min[static_cast<int>(a)] > m.bounds_max[static_cast<int>(a)])
      throw fail(32 + 4 * a, std::string("bounds min ") + kAxis[a] + " " + show_float(m.bounds_min[static_cast<int>(a)]) +
                                 " is greater than max " + show_float(m.bounds_max[static_cast<int>(a)]));
  }
  m.params.downsample_voxel_m = get_f32(b, 56);
  m.params.index_voxel_m = get_f32(b, 60);
  if (!std::isfinite(m.params.downsample_voxel_m) || m.params.downsample_voxel_m < 0.0f)
    throw fail(56, "downsample voxel edge " + show_float(m.params.downsample_voxel_m) + ", expected a finite value >= 0 m");
  if (!std::isfinite(m.params.index_voxel_m) || m.params.index_voxel_m <= 0.0f)
    throw fail(60, "index voxel edge " + show_float(m.params.index_voxel_m) + ", expected a finite value > 0 m");
  std::memcpy(m.hash.data(), b.data() + kMapHashedHeaderBytes, kHashBytes);
  const ContentHash actual = compute_map_hash(b);
  if (actual != m.hash)
    throw fail(64, "content hash mismatch: the header says " + to_hex(m.hash) + ", the content hashes to " +
                       to_hex(actual) + " — the file is corrupt or was modified");
  // Points: finite, inside the stated bounds, and the stated bounds are tight. One bulk copy (the file is
  // little-endian float32 x y z, as this host: the vector then holds exactly the decoded values), then one
  // branch-free pass: every value within [min, max] (with finite bounds that also rules out NaN and ±inf)
  // and the points' own box. Only when a value fails is the file walked again in order, to name the first
  // bad value exactly as a per-value check would. (Per-value decoding with a check each took ≈ 0.3 s of the
  // ≈ 0.6 s decode at 10 M points; the BLAKE2b hash above is most of the rest.)
  static_assert(std::endian::native == std::endian::little, "decode_map copies little-endian floats as they are");
  static_assert(sizeof(MapPoint) == kMapPointBytes, "MapPoint must be three packed floats");
  std::vector<MapPoint> points(static_cast<std::size_t>(count));  // MapPoint's constructor does not zero-fill
  if (count > 0) std::memcpy(static_cast<void*>(points.data()), b.data() + kMapHeaderBytes, kMapPointBytes * points.size());
  const float min_x = m.bounds_min.x(), min_y = m.bounds_min.y(), min_z = m.bounds_min.z();
  const float max_x = m.bounds_max.x(), max_y = m.bounds_max.y(), max_z = m.bounds_max.z();
  bool all_inside = true;
  MapPoint lo = MapPoint::Zero();
  MapPoint hi = MapPoint::Zero();
  if (!points.empty()) {
    float lx = points[0].x(), ly = points[0].y(), lz = points[0].z();
    float hx = lx, hy = ly, hz = lz;
    for (const MapPoint& p : points) {
      const float x = p.x(), y = p.y(), z = p.z();
      all_inside &= (x >= min_x) & (x <= max_x) & (y >= min_y) & (y <= max_y) & (z >= min_z) & (z <= max_z);
      // std::min/max with the running value first, as cwiseMin/cwiseMax (the same result for ±0 too).
      lx = std::min(lx, x);
      ly = std::min(ly, y);
      lz = std::min(lz, z);
      hx = std::max(hx, x);
      hy = std::max(hy, y);
      hz = std::max(hz, z);
    }
    lo = MapPoint(lx, ly, lz);
    hi = MapPoint(hx, hy, hz);
  }
  if (!all_inside) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::size_t at = kMapHeaderBytes + kMapPointBytes * i;
      for (std::size_t a = 0; a < 3; ++a) {
        const float v = points[i][static_cast<int>(a)];
        if (!std::isfinite(v))
          throw fail(at + 4 * a, "point " + std::to_string(i) + " " + kAxis[a] + " is " + show_float(v) +
                                     ", expected a finite number");
        if (v < m.bounds_min[static_cast<int>(a)] || v > m.bounds_max[static_cast<int>(a)])
          throw fail(at + 4 * a, "point " + std::to_string(i) + " " + kAxis[a] + " = " + show_float(v) +
                                     " lies outside the header bounds [" + show_float(m.bounds_min[static_cast<int>(a)]) +
                                     ", " + show_float(m.bounds_max[static_cast<int>(a)]) + "]");
      }
    }
  }
  if (lo != m.bounds_min || hi != m.bounds_max)
    throw fail(32, "header bounds are not the points' bounds: points span [" + show_float(lo.x()) + ", " +
                       show_float(lo.y()) + ", " + show_float(lo.z()) + "]…[" + show_float(hi.x()) + ", " +
                       show_float(hi.y()) + ", " + show_float(hi.z()) + "]");
  m.version = version;
  m.classes.assign(points.size(), field::MaterialClass::Unknown);
  if (version >= 2) {
    const std::size_t first = kMapHeaderBytes + kMapPointBytes * points.size();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto byte = static_cast<std::uint8_t>(b[first + i]);
      const auto c = field::material_class_from_byte(byte);
      if (!c)
        throw fail(first + i, "point " + std::to_string(i) + " has class byte " + std::to_string(byte) +
                                  ", expected 0 unknown, 1 blast, 2 structure or 3 restricted");
      m.classes[i] = *c;
    }
  }
  m.points = std::move(points);
  return m;
}

std::vector<MapPoint> points_of_class(const MapFile& map, field::MaterialClass c) {
  std::vector<MapPoint> out;
  for (std::size_t i = 0; i < map.points.size() && i < map.classes.size(); ++i)
    if (map.classes[i] == c) out.push_back(map.points[i]);
  return out;
}

std::array<std::size_t, field::kMaterialClassCount> class_counts(const std::vector<field::MaterialClass>& classes) {
  std::array<std::size_t, field::kMaterialClassCount> n{};
  for (const field::MaterialClass c : classes) {
    const auto i = static_cast<std::size_t>(c);
    if (i < n.size()) ++n[i];
  }
  return n;
}

MapFile read_map_file(const std::string& path) {
  PosixFileSystem fs;
  const auto bytes = fs.read(path);
  if (!bytes) throw std::runtime_error(path + ": cannot read the map file (missing or unreadable)");
  return decode_map(*bytes, path);
}

void write_map_file(const std::string& path, const std::vector<MapPoint>& points, const MapParams& params) {
  PosixFileSystem fs;
  write_file_atomically(fs, path, encode_map(points, params));
}

void write_map_file(const std::string& path, const std::vector<MapPoint>& points,
                    const std::vector<field::MaterialClass>& classes, const MapParams& params) {
  PosixFileSystem fs;
  write_file_atomically(fs, path, encode_map(points, classes, params));
}

}  // namespace vf2::board
