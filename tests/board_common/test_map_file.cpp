// The vf2 map file: byte layout, round trip, and every malformation the strict loader must refuse.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "vf2/board/map_file.hpp"

using namespace vf2::board;
using vf2::MapPoint;

namespace {

std::vector<MapPoint> sample() { return {{0.f, 0.f, 0.f}, {1.f, -2.f, 0.5f}, {-0.25f, 3.f, 1.f}}; }

void set_u32(std::string& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
void set_f32(std::string& b, std::size_t at, float v) { set_u32(b, at, std::bit_cast<std::uint32_t>(v)); }
void rehash(std::string& b) {
  const ContentHash h = compute_map_hash(b);
  std::memcpy(b.data() + 64, h.data(), h.size());
}
std::string error_of(const std::string& bytes) {
  try {
    (void)decode_map(bytes, "m.vf2map");
  } catch (const MapFormatError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("map file byte layout matches the documented table") {
  const std::string b = encode_map(sample(), MapParams{0.05f, 0.1f});
  REQUIRE(b.size() == 96 + 3 * 12 + 3);  // version 2: a class byte per point after the points
  CHECK(b.substr(0, 8) == std::string("VF2MAP\x1a\n", 8));
  CHECK(b.substr(8, 4) == std::string("\x02\0\0\0", 4));           // version 2, little-endian
  CHECK(b.substr(12, 4) == std::string("\x0d\x0c\x0b\x0a", 4));    // endianness marker 0x0A0B0C0D
  CHECK(b.substr(16, 4) == std::string("\x60\0\0\0", 4));           // header size 96
  CHECK(b.substr(20, 4) == std::string(4, '\0'));                   // flags
  CHECK(b.substr(24, 8) == std::string("\x03\0\0\0\0\0\0\0", 8));   // count 3
  float f = 0;
  std::memcpy(&f, b.data() + 32, 4);  // min x
  CHECK(f == -0.25f);
  std::memcpy(&f, b.data() + 36, 4);  // min y
  CHECK(f == -2.f);
  std::memcpy(&f, b.data() + 52, 4);  // max z
  CHECK(f == 1.f);
  std::memcpy(&f, b.data() + 56, 4);
  CHECK(f == 0.05f);
  std::memcpy(&f, b.data() + 60, 4);
  CHECK(f == 0.1f);
  std::memcpy(&f, b.data() + 96 + 12 + 4, 4);  // point 1 y
  CHECK(f == -2.f);
  // The hash is BLAKE2b-256 over the first 64 header bytes and the points.
  CHECK(compute_map_hash(b) == blake2b_256(b.substr(0, 64), b.substr(96)));
  CHECK(std::memcmp(b.data() + 64, compute_map_hash(b).data(), 32) == 0);
}

TEST_CASE("map file round trip") {
  const std::string b = encode_map(sample(), MapParams{0.0f, 0.1f});
  const MapFile m = decode_map(b, "m");
  CHECK(m.points == sample());
  CHECK(m.bounds_min == MapPoint(-0.25f, -2.f, 0.f));
  CHECK(m.bounds_max == MapPoint(1.f, 3.f, 1.f));
  CHECK(m.params.downsample_voxel_m == 0.0f);
  CHECK(m.params.index_voxel_m == 0.1f);
  CHECK(m.hash == compute_map_hash(b));
  CHECK(encode_map(m.points, m.params) == b);  // deterministic bytes
  // Empty map: zero bounds.
  const MapFile empty = decode_map(encode_map({}, MapParams{}), "e");
  CHECK(empty.points.empty());
  CHECK(empty.bounds_min == MapPoint::Zero());
}

TEST_CASE("map file writer refuses what the loader would refuse") {
  CHECK_THROWS_WITH(encode_map({{0.f, std::nanf(""), 0.f}}, MapParams{}), "map point 0 is not finite");
  CHECK_THROWS_WITH(encode_map({}, MapParams{0.f, 0.f}), "map index voxel edge must be finite and > 0 m");
  CHECK_THROWS_WITH(encode_map({}, MapParams{-1.f, 0.1f}), "map downsample voxel edge must be finite and >= 0 m");
}

TEST_CASE("map file malformations get the byte offset and what was expected") {
  const std::string good = encode_map(sample(), MapParams{});
  SECTION("truncated header") {
    CHECK(error_of(good.substr(0, 50)) == "m.vf2map: byte 50: truncated header: the file has 50 bytes, the header needs 96");
    CHECK(error_of("") == "m.vf2map: byte 0: truncated header: the file has 0 bytes, the header needs 96");
  }
  SECTION("bad magic") {
    std::string b = good;
    b[0] = 'P';
    CHECK(error_of(b) == "m.vf2map: byte 0: bad magic: expected 56 46 32 4d 41 50 1a 0a (\"VF2MAP\\x1a\\n\"), found "
                         "50 46 32 4d 41 50 1a 0a — not a vf2 map file");
  }
  SECTION("wrong version") {
    std::string b = good;
    set_u32(b, 8, 3);
    CHECK(error_of(b) == "m.vf2map: byte 8: unsupported version 3: this build reads versions 1 and 2");
  }
  SECTION("big-endian writer") {
    std::string b = good;
    set_u32(b, 12, 0x0D0C0B0Au);
    CHECK(error_of(b) == "m.vf2map: byte 12: endianness marker is byte-swapped: the file was written big-endian");
    set_u32(b, 12, 7);
    CHECK(error_of(b) == "m.vf2map: byte 12: bad endianness marker 0x7, expected 0xa0b0c0d");
  }
  SECTION("header size and flags") {
    std::string b = good;
    set_u32(b, 16, 128);
    CHECK(error_of(b) == "m.vf2map: byte 16: header size 128, expected 96");
    b = good;
    set_u32(b, 20, 1);
    CHECK(error_of(b) == "m.vf2map: byte 20: flags 0x1: no flags are defined in version 2, expected 0");
  }
  SECTION("count vs size") {
    CHECK(error_of(good.substr(0, good.size() - 1)) ==
          "m.vf2map: byte 24: point count 3 needs 39 bytes of points and classes (13 per point), the file has 38 after the "
          "header (truncated?)");
    CHECK(error_of(good + "xyz") ==
          "m.vf2map: byte 24: point count 3 needs 39 bytes of points and classes (13 per point), the file has 42 after the "
          "header (trailing bytes?)");
    std::string b = good;
    for (std::size_t i = 24; i < 32; ++i) b[i] = '\xff';  // hostile count: 2^64 − 1
    CHECK(error_of(b) == "m.vf2map: byte 24: point count 18446744073709551615 needs more than 2^64 bytes of points and "
                         "classes (13 per point), the file has 39 after the header (truncated?)");
  }
  SECTION("hash mismatch") {
    std::string b = good;
    b[96 + 5] ^= 0x10;  // one bit of a point
    CHECK_THAT(error_of(b), Catch::StartsWith("m.vf2map: byte 64: content hash mismatch: the header says " +
                                              to_hex(compute_map_hash(good))) &&
                                Catch::EndsWith("— the file is corrupt or was modified"));
    b = good;
    b[70] ^= 1;  // the hash itself
    CHECK_THAT(error_of(b), Catch::StartsWith("m.vf2map: byte 64: content hash mismatch"));
  }
  SECTION("NaN point (with a consistent hash)") {
    std::string b = good;
    set_f32(b, 96 + 12 * 2 + 4, std::numeric_limits<float>::quiet_NaN());
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 124: point 2 y is nan, expected a finite number");
    set_f32(b, 96 + 12 * 2 + 4, std::numeric_limits<float>::infinity());
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 124: point 2 y is inf, expected a finite number");
  }
  SECTION("bounds") {
    std::string b = good;
    set_f32(b, 44, 0.5f);  // max x below point 1's x = 1
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 108: point 1 x = 1 lies outside the header bounds [-0.25, 0.5]");
    b = good;
    set_f32(b, 44, 2.0f);  // max x not tight
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 32: header bounds are not the points' bounds: points span [-0.25, -2, 0]…[1, 3, 1]");
    b = good;
    set_f32(b, 32, 5.0f);
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 32: bounds min x 5 is greater than max 1");
    b = good;
    set_f32(b, 40, std::numeric_limits<float>::quiet_NaN());
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 40: bounds min z is not finite");
  }
  SECTION("voxel parameters") {
    std::string b = good;
    set_f32(b, 60, 0.f);
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 60: index voxel edge 0, expected a finite value > 0 m");
    b = good;
    set_f32(b, 56, -1.f);
    rehash(b);
    CHECK(error_of(b) == "m.vf2map: byte 56: downsample voxel edge -1, expected a finite value >= 0 m");
  }
  SECTION("every truncation and every single-bit flip is refused") {
    for (std::size_t n = 0; n < good.size(); ++n) CHECK_THROWS_AS(decode_map(good.substr(0, n), "m"), MapFormatError);
    for (std::size_t i = 0; i < good.size(); ++i)
      for (int bit = 0; bit < 8; ++bit) {
        std::string b = good;
        b[i] = static_cast<char>(b[i] ^ (1 << bit));
        CHECK_THROWS_AS(decode_map(b, "m"), MapFormatError);
      }
  }
}

TEST_CASE("map file on disk: atomic write and read back") {
  char tmpl[] = "/tmp/vf2_map_test_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const std::string path = std::string(tmpl) + "/scene.vf2map";
  write_map_file(path, sample(), MapParams{});
  const MapFile m = read_map_file(path);
  CHECK(m.points == sample());
  CHECK_THROWS_WITH(read_map_file(path + ".missing"), path + ".missing: cannot read the map file (missing or unreadable)");
  std::remove(path.c_str());
  std::remove(tmpl);
}

TEST_CASE("map file decode: the bulk copy names the first bad value in file order, and keeps every bit") {
  // Points with ±0 and values on the bounds themselves; decode must give back exactly the encoded bits.
  std::vector<MapPoint> pts;
  for (int i = 0; i < 1000; ++i) {
    const float t = static_cast<float>(i) / 999.0f;
    pts.emplace_back(i % 7 == 0 ? -0.0f : t * 3.0f - 1.0f, -t, i % 5 == 0 ? 0.0f : 2.0f * t);
  }
  const std::string good = encode_map(pts, MapParams{});
  const MapFile m = decode_map(good, "m.vf2map");
  REQUIRE(m.points.size() == pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int a = 0; a < 3; ++a) CHECK(std::bit_cast<std::uint32_t>(m.points[i][a]) == std::bit_cast<std::uint32_t>(pts[i][a]));
  // Two bad values: an out-of-bounds z of point 700 and a NaN x of point 300: point 300 is named.
  std::string b = good;
  set_f32(b, 96 + 12 * 700 + 8, 1e6f);
  set_f32(b, 96 + 12 * 300 + 0, std::numeric_limits<float>::quiet_NaN());
  rehash(b);
  CHECK(error_of(b) == "m.vf2map: byte 3696: point 300 x is nan, expected a finite number");
  // Within one point, x before z: point 300 z out of bounds and point 300 x −inf → x is named.
  b = good;
  set_f32(b, 96 + 12 * 300 + 8, -5.0f);
  set_f32(b, 96 + 12 * 300 + 0, -std::numeric_limits<float>::infinity());
  rehash(b);
  CHECK(error_of(b) == "m.vf2map: byte 3696: point 300 x is -inf, expected a finite number");
  b = good;
  set_f32(b, 96 + 12 * 300 + 8, -5.0f);
  rehash(b);
  CHECK_THAT(error_of(b), Catch::StartsWith("m.vf2map: byte 3704: point 300 z = -5 lies outside the header bounds [0, "));
}

namespace {
using vf2::field::MaterialClass;
// A version-1 file as vf2 wrote it before classes existed: the version-2 bytes without the class bytes.
std::string as_version_1(std::string v2, std::size_t points) {
  v2.resize(96 + 12 * points);
  set_u32(v2, 8, 1);
  rehash(v2);
  return v2;
}
}  // namespace

TEST_CASE("map file classes: round trip, hashed, version 1 read as unknown, bad class bytes named") {
  const std::vector<MaterialClass> cls{MaterialClass::Blast, MaterialClass::Restricted, MaterialClass::Structure};
  const std::string b = encode_map(sample(), cls, MapParams{});
  REQUIRE(b.size() == 96 + 3 * 13);
  CHECK(static_cast<int>(b[96 + 36]) == 1);
  CHECK(static_cast<int>(b[96 + 37]) == 3);
  CHECK(static_cast<int>(b[96 + 38]) == 2);
  const MapFile m = decode_map(b, "m");
  CHECK(m.version == 2);
  CHECK(m.classes == cls);
  CHECK(points_of_class(m, MaterialClass::Restricted) == std::vector<MapPoint>{sample()[1]});
  CHECK(class_counts(m.classes) == std::array<std::size_t, 4>{0, 1, 1, 1});
  // The hash covers the classes: the same points with another class hash differently.
  std::vector<MaterialClass> other = cls;
  other[1] = MaterialClass::Blast;
  CHECK(decode_map(encode_map(sample(), other, MapParams{}), "m").hash != m.hash);
  // Without classes: every point unknown.
  CHECK(decode_map(encode_map(sample(), MapParams{}), "m").classes == std::vector<MaterialClass>(3, MaterialClass::Unknown));

  SECTION("a version-1 file is read, every point unknown") {
    const MapFile v1 = decode_map(as_version_1(b, 3), "old.vf2map");
    CHECK(v1.version == 1);
    CHECK(v1.points == sample());
    CHECK(v1.classes == std::vector<MaterialClass>(3, MaterialClass::Unknown));
    CHECK(error_of(as_version_1(b, 3) + "x") ==
          "m.vf2map: byte 24: point count 3 needs 36 bytes of points, the file has 37 after the header (trailing bytes?)");
  }
  SECTION("a class byte outside 0..3 is refused with its byte and point") {
    std::string bad = b;
    bad[96 + 36 + 2] = 7;
    rehash(bad);
    CHECK(error_of(bad) == "m.vf2map: byte 134: point 2 has class byte 7, expected 0 unknown, 1 blast, 2 structure or 3 restricted");
  }
  SECTION("truncated class data") {
    CHECK_THAT(error_of(b.substr(0, b.size() - 2)), Catch::Contains("the file has 37 after the header (truncated?)"));
  }
  SECTION("the writer refuses a class list of the wrong length") {
    CHECK_THROWS_WITH(encode_map(sample(), std::vector<MaterialClass>(2), MapParams{}),
                      "map classes: 2 classes for 3 points (one per point needed)");
  }
}
