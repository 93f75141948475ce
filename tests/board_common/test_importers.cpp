// Importers against the fixture files (fixtures/make_fixtures.py writes them): every good file yields the
// six reference points, every malformed one the exact message.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "vf2/board/lzf.hpp"
#include "vf2/board/point_import.hpp"

using namespace vf2::board;
using vf2::MapPoint;

namespace {

std::string fixture(const std::string& name) {
  std::ifstream f(std::string(VF2_BOARD_FIXTURES) + "/" + name, std::ios::binary);
  REQUIRE(f.good());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

ImportedCloud load(const std::string& name, double scale = 1.0) {
  const auto fmt = format_from_path(name);
  REQUIRE(fmt);
  return import_cloud(fixture(name), *fmt, name, scale);
}

std::string error_of(const std::string& name) {
  try {
    (void)load(name);
  } catch (const ImportError& e) {
    return e.what();
  }
  return "(no error)";
}

// Byte offset of the data section: just after the line that starts with `last_header_line`.
std::size_t data_offset(const std::string& name, const std::string& last_header_line) {
  const std::string b = fixture(name);
  return b.find('\n', b.find(last_header_line)) + 1;
}

const std::vector<MapPoint> kReference = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {-0.5f, 0.25f, 2}};

}  // namespace

TEST_CASE("PCD fixtures of every encoding import the reference points") {
  for (const char* name : {"cloud_ascii.pcd", "cloud_binary.pcd", "cloud_binary_compressed.pcd", "cloud_binary_f8.pcd"}) {
    INFO(name);
    const ImportedCloud c = load(name);
    CHECK(c.points == kReference);
    CHECK(c.dropped_non_finite == 1);  // the NaN "no return" point
  }
  CHECK(load("cloud_ascii.pcd").encoding == "PCD ascii");
  CHECK(load("cloud_binary_compressed.pcd").encoding == "PCD binary_compressed");
}

TEST_CASE("PLY fixtures import the reference points") {
  for (const char* name : {"cloud_ascii.ply", "cloud_binary.ply"}) {
    INFO(name);
    const ImportedCloud c = load(name);
    CHECK(c.points == kReference);
    CHECK(c.dropped_non_finite == 1);
  }
  CHECK(load("cloud_binary.ply").encoding == "PLY binary_little_endian");
}

TEST_CASE("XYZ and CSV fixtures import the reference points") {
  for (const char* name : {"cloud.xyz", "cloud.csv", "cloud_cloudcompare.txt"}) {
    INFO(name);
    CHECK(load(name).points == kReference);
  }
  CHECK(load("cloud_cloudcompare.txt").dropped_non_finite == 1);
  CHECK(load("cloud.csv").encoding == "XYZ (comma separated)");
  CHECK(load("cloud.xyz").encoding == "XYZ (whitespace separated)");
  // Millimetre files are scaled at the edge.
  const ImportedCloud mm = load("cloud.xyz", 1e-3);
  CHECK(mm.points[5].isApprox(MapPoint(-0.5e-3f, 0.25e-3f, 2e-3f)));
}

TEST_CASE("PCD malformations: exact messages") {
  CHECK(error_of("bad_pcd_no_z.pcd") == "bad_pcd_no_z.pcd: line 3: FIELDS has no z: a map needs x, y and z");
  CHECK(error_of("bad_pcd_type.pcd") == "bad_pcd_type.pcd: line 5: TYPE 'Q' of field z: expected F, I or U");
  CHECK(error_of("bad_pcd_size_count.pcd") == "bad_pcd_size_count.pcd: line 4: SIZE has 3 entries, FIELDS has 4");
  CHECK(error_of("bad_pcd_points.pcd") == "bad_pcd_points.pcd: line 11: POINTS 7 is not WIDTH × HEIGHT = 6 × 1");
  CHECK(error_of("bad_pcd_keyword.pcd") ==
        "bad_pcd_keyword.pcd: line 10: unknown header keyword 'COLOUR', expected one of VERSION FIELDS SIZE TYPE COUNT "
        "WIDTH HEIGHT VIEWPOINT POINTS DATA");
  CHECK(error_of("bad_pcd_no_data.pcd") == "bad_pcd_no_data.pcd: line 10: the header ends early at byte " +
                                               std::to_string(fixture("bad_pcd_no_data.pcd").size()) +
                                               " without a DATA line (truncated?)");
  CHECK(error_of("bad_pcd_ascii_short.pcd") == "bad_pcd_ascii_short.pcd: line 17: expected 4 values per point, found 3");
  CHECK(error_of("bad_pcd_ascii_number.pcd") == "bad_pcd_ascii_number.pcd: line 14: field y: '1.0.0' is not a number");
  CHECK(error_of("bad_pcd_ascii_truncated.pcd") ==
        "bad_pcd_ascii_truncated.pcd: line 17: the data ends after 5 of 7 points (truncated?)");
  const std::size_t h = data_offset("bad_pcd_binary_truncated.pcd", "DATA");
  CHECK(error_of("bad_pcd_binary_truncated.pcd") ==
        "bad_pcd_binary_truncated.pcd: byte " + std::to_string(h + 93) + ": truncated point data (7 points × 14 bytes): " +
            "expected 98 bytes from byte " + std::to_string(h) + " to byte " + std::to_string(h + 98) +
            ", the file ends at byte " + std::to_string(h + 93) + " (5 bytes missing)");
  CHECK(error_of("bad_pcd_binary_trailing.pcd") == "bad_pcd_binary_trailing.pcd: byte " + std::to_string(h + 98) +
                                                       ": 3 unexpected bytes after the point data (7 points × 14 bytes)");
  const std::size_t hc = data_offset("bad_pcd_compressed_size.pcd", "DATA");
  CHECK(error_of("bad_pcd_compressed_size.pcd") == "bad_pcd_compressed_size.pcd: byte " + std::to_string(hc + 4) +
                                                       ": uncompressed size 102 does not match POINTS 7 × 14 bytes = 98");
  CHECK(error_of("bad_pcd_compressed_backref.pcd") ==
        "bad_pcd_compressed_backref.pcd: byte " + std::to_string(hc + 8) +
            ": corrupt compressed data: back-reference 1 bytes back, but only 0 bytes are decoded so far");
  const std::string truncated = fixture("bad_pcd_compressed_truncated.pcd");
  const std::size_t stated = static_cast<unsigned char>(truncated[hc]);  // compressed size (< 256 here)
  CHECK(error_of("bad_pcd_compressed_truncated.pcd") ==
        "bad_pcd_compressed_truncated.pcd: byte " + std::to_string(truncated.size()) + ": truncated compressed data: expected " +
            std::to_string(stated) + " bytes from byte " + std::to_string(hc + 8) + " to byte " +
            std::to_string(hc + 8 + stated) + ", the file ends at byte " + std::to_string(truncated.size()) +
            " (3 bytes missing)");
}

TEST_CASE("PCD cut inside its header: says the header ends early, at which byte (not 'unknown keyword')") {
  const std::string good = fixture("cloud_ascii.pcd");
  const auto count = good.find("COUNT");
  REQUIRE(count != std::string::npos);
  const std::string cut = good.substr(0, count + 1);  // "... TYPE F F F F\nC"
  const auto line = 1 + std::count(cut.begin(), cut.end(), '\n');
  try {
    (void)import_cloud(cut, CloudFormat::Pcd, "cut.pcd");
    FAIL("expected an error");
  } catch (const ImportError& e) {
    CHECK(std::string(e.what()) == "cut.pcd: line " + std::to_string(line) + ": the header ends early at byte " +
                                       std::to_string(cut.size()) + ", inside the line 'C' (truncated?)");
  }
}

TEST_CASE("PCD of binary garbage: the message echoes printable bytes only, escaped, with the byte offset") {
  std::string garbage;
  for (int i = 0; i < 256; ++i) garbage.push_back(static_cast<char>((i * 37 + 11) & 0xff));
  try {
    (void)import_cloud(garbage, CloudFormat::Pcd, "garbage.pcd");
    FAIL("expected an error");
  } catch (const ImportError& e) {
    const std::string m = e.what();
    for (const char c : m) {
      // Printable ASCII, or the UTF-8 bytes of the message's own "…".
      CHECK(((static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) ||
             static_cast<unsigned char>(c) >= 0x80));
    }
    CHECK(m == "garbage.pcd: line 1: binary bytes in the text header at byte 0: '"
               "\\x0b0Uz\\x9f\\xc4\\xe9\\x0e3X}\\xa2\\xc7\\xec\\x116[\\x80\\xa5\\xca\\xef\\x149^\\x83\\xa8\\xcd\\xf2\\x17<a\\x86\\xab\\xd0\\xf5\\x1a?d\\x89\\xae…' (not a PCD file, or a corrupt header)");
  }
}

TEST_CASE("PLY malformations: exact messages") {
  CHECK(error_of("bad_ply_magic.ply") == "bad_ply_magic.ply: line 1: expected \"ply\" as the first line (not a PLY file)");
  CHECK(error_of("bad_ply_big_endian.ply") ==
        "bad_ply_big_endian.ply: line 2: binary_big_endian PLY is not supported: convert to ascii or binary_little_endian");
  CHECK(error_of("bad_ply_no_vertex.ply") == "bad_ply_no_vertex.ply: line 9: the header declares no vertex element");
  CHECK(error_of("bad_ply_no_y.ply") == "bad_ply_no_y.ply: line 4: the vertex element has no property y: a map needs x, y and z");
  CHECK(error_of("bad_ply_no_end_header.ply") == "bad_ply_no_end_header.ply: line 8: the header ends without end_header");
  CHECK(error_of("bad_ply_property_type.ply") == "bad_ply_property_type.ply: line 8: unknown property type 'colour'");
  CHECK(error_of("bad_ply_ascii_number.ply") == "bad_ply_ascii_number.ply: line 12: vertex 2 property y: 'one' is not a number");
  CHECK(error_of("bad_ply_ascii_values.ply") == "bad_ply_ascii_values.ply: line 14: vertex 4: expected 4 values, found 5");
  CHECK(error_of("bad_ply_ascii_truncated.ply") ==
        "bad_ply_ascii_truncated.ply: line 14: the data ends after 4 of 7 vertex lines (truncated?)");
  const std::size_t h = data_offset("bad_ply_binary_truncated.ply", "end_header");
  CHECK(error_of("bad_ply_binary_truncated.ply") == "bad_ply_binary_truncated.ply: byte " + std::to_string(h + 163) +
                                                        ": truncated data: vertex 6 of 7 needs 8 more bytes for property y at byte " +
                                                        std::to_string(h + 159) + ", the file ends");
}

TEST_CASE("XYZ/CSV malformations: exact messages") {
  CHECK(error_of("bad_xyz_columns.xyz") == "bad_xyz_columns.xyz: line 2: expected at least 3 columns (x y z), found 2");
  CHECK(error_of("bad_xyz_number.csv") == "bad_xyz_number.csv: line 4: column 2 (y): 'abc' is not a number");
  CHECK(error_of("bad_xyz_header.csv") == "bad_xyz_header.csv: line 1: the header line names no column z (found 'x,y,depth')");
  CHECK(error_of("bad_xyz_separator.csv") ==
        "bad_xyz_separator.csv: line 2: this line is whitespace separated, the file's first line is comma separated");
  CHECK(error_of("bad_xyz_empty_field.csv") == "bad_xyz_empty_field.csv: line 2: column 2 (y) is empty");
}

TEST_CASE("every truncation of the binary fixtures is refused or yields a prefix-free error, never garbage") {
  for (const char* name : {"cloud_binary.pcd", "cloud_binary_compressed.pcd", "cloud_binary.ply"}) {
    const std::string good = fixture(name);
    const auto fmt = format_from_path(name);
    for (std::size_t n = 0; n < good.size(); ++n) {
      INFO(name << " cut to " << n << " bytes");
      bool threw = false;
      try {
        const ImportedCloud c = import_cloud(good.substr(0, n), *fmt, name);
        // PLY stops after the vertices: a file cut inside the trailing face element still has every vertex.
        CHECK(c.points == kReference);
      } catch (const ImportError&) {
        threw = true;
      }
      if (std::string(name) != "cloud_binary.ply") CHECK(threw);
    }
  }
}

TEST_CASE("format from the file name") {
  CHECK(format_from_path("a/b/Scan.PCD") == CloudFormat::Pcd);
  CHECK(format_from_path("x.ply") == CloudFormat::Ply);
  CHECK(format_from_path("x.csv") == CloudFormat::Xyz);
  CHECK(format_from_path("x.txt") == CloudFormat::Xyz);
  CHECK_FALSE(format_from_path("x.las"));
  CHECK_FALSE(format_from_path("dir.d/file"));
}

TEST_CASE("LZF: hand-built streams decode as the format describes") {
  // Literal run "abc" (ctrl 2 = 3 bytes), then ctrl 0x60 (L = 3 → 5 bytes) at distance 0 + 1: repeats 'c'.
  const std::string s1 = std::string("\x02" "abc", 4) + std::string("\x60\x00", 2);  // ctrl 0x60: L = 3 → 5 bytes, distance 1
  CHECK(lzf_decompress(s1, 8) == "abcccccc");
  // Long back-reference: ctrl 0xE0 (L = 7) + extra 10 → 19 bytes, distance 3.
  const std::string s2 = std::string("\x02" "xyz", 4) + std::string("\xe0\x0a\x02", 3);
  CHECK(lzf_decompress(s2, 22) == "xyzxyzxyzxyzxyzxyzxyz" + std::string("x"));
  CHECK_THROWS_WITH(lzf_decompress(s1, 7), "data expands beyond the stated uncompressed size of 7 bytes");
  CHECK_THROWS_WITH(lzf_decompress(s1, 9), "data expands to 8 bytes, the stated uncompressed size is 9");
  CHECK_THROWS_WITH(lzf_decompress(std::string("\x05" "ab", 3), 6),
                    "literal run of 6 bytes runs past the end of the compressed data (2 left)");
  CHECK_THROWS_WITH(lzf_decompress(std::string("\x00" "a" "\xe0", 3), 20),
                    "back-reference length byte missing at the end of the compressed data");
  CHECK_THROWS_WITH(lzf_decompress(std::string("\x00" "a" "\x20", 3), 20),
                    "back-reference offset byte missing at the end of the compressed data");
  try {
    (void)lzf_decompress(std::string("\x00" "a" "\x20\x05", 4), 20);
    FAIL("expected an error");
  } catch (const LzfError& e) {
    CHECK(e.offset() == 2);
    CHECK(std::string(e.what()) == "back-reference 6 bytes back, but only 1 bytes are decoded so far");
  }
}

TEST_CASE("LZF: compressor output round-trips") {
  std::string data;
  std::uint32_t x = 12345;
  for (int i = 0; i < 20000; ++i) {
    x = x * 1664525u + 1013904223u;
    data.push_back(static_cast<char>(i % 300 < 150 ? 'a' + (i % 7) : static_cast<char>(x >> 24)));
  }
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{33}, std::size_t{5000}, data.size()}) {
    const std::string in = data.substr(0, n);
    const std::string z = lzf_compress(in);
    CHECK(lzf_decompress(z, in.size()) == in);
  }
  CHECK(lzf_compress(data).size() < data.size());
}

namespace {
// A PCD of `pts` with fields x y z intensity (16-byte records), as ascii ("%.9g" round-trips a float) or binary.
std::string pcd_xyzi(const std::vector<MapPoint>& pts, bool binary) {
  std::string out = "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " +
                    std::to_string(pts.size()) + "\nHEIGHT 1\nPOINTS " + std::to_string(pts.size()) + "\nDATA " +
                    (binary ? "binary\n" : "ascii\n");
  char buf[128];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float rec[4] = {pts[i].x(), pts[i].y(), pts[i].z(), static_cast<float>(i)};
    if (binary) {
      out.append(reinterpret_cast<const char*>(rec), sizeof rec);  // little-endian host, as PCD
    } else {
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %.9g\n", static_cast<double>(rec[0]), static_cast<double>(rec[1]),
                    static_cast<double>(rec[2]), static_cast<double>(rec[3]));
      out += buf;
    }
  }
  return out;
}
}  // namespace

TEST_CASE("binary PCD float32 fast path: same points, order and drops as the value-by-value paths") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  std::vector<MapPoint> pts;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 5000; ++i) {
    MapPoint p(u(rng), u(rng), u(rng));
    if (i % 97 == 0) p.y() = nan;
    if (i % 131 == 0) p.z() = -inf;
    if (i % 11 == 0) p.x() = -0.0f;
    if (i % 13 == 0) p.z() = std::numeric_limits<float>::denorm_min();
    pts.push_back(p);
  }
  std::vector<MapPoint> expected;
  for (const MapPoint& p : pts)
    if (p.allFinite()) expected.push_back(p);
  const std::size_t dropped = pts.size() - expected.size();
  auto same_bits = [](const std::vector<MapPoint>& a, const std::vector<MapPoint>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(MapPoint)) == 0;
  };
  // Fast path (float32, scale 1) against the ascii reader of the same values.
  const ImportedCloud bin = import_pcd(pcd_xyzi(pts, true), "b.pcd");
  const ImportedCloud asc = import_pcd(pcd_xyzi(pts, false), "a.pcd");
  CHECK(bin.dropped_non_finite == dropped);
  CHECK(asc.dropped_non_finite == dropped);
  CHECK(same_bits(bin.points, expected));
  CHECK(same_bits(asc.points, expected));
  // With a scale the value-by-value path runs: float(double(v) × scale) for each value.
  const ImportedCloud mm = import_pcd(pcd_xyzi(pts, true), "b.pcd", 0.001);
  REQUIRE(mm.points.size() == expected.size());
  bool all_scaled = true;
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (int a = 0; a < 3; ++a)
      all_scaled &= std::bit_cast<std::uint32_t>(mm.points[i][a]) ==
                    std::bit_cast<std::uint32_t>(static_cast<float>(static_cast<double>(expected[i][a]) * 0.001));
  CHECK(all_scaled);
}

TEST_CASE("XYZ import with the reused field vector: every line's own columns") {
  // Lines of different widths one after the other: a stale field of a longer earlier line must not leak.
  const ImportedCloud c = import_xyz("1 2 3 4 5\n6 7 8\n9 10 11 12\n", "w.xyz");
  CHECK(c.points == std::vector<MapPoint>{{1, 2, 3}, {6, 7, 8}, {9, 10, 11}});
  CHECK_THROWS_WITH(import_xyz("1 2 3 4 5\n6 7\n", "w.xyz"), "w.xyz: line 2: expected at least 3 columns (x y z), found 2");
  CHECK(import_xyz("", "e.xyz").points.empty());
  CHECK(import_xyz("1 2 3", "n.xyz").points == std::vector<MapPoint>{{1, 2, 3}});  // no final newline
}
