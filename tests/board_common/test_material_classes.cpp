// Material classes through the importers: a label field of PCD (ascii, binary, binary_compressed) and
// PLY (ascii, binary), label maps, intensity bands, and the errors that name file, field and point.
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <functional>
#include <cstring>
#include <string>

#include "vf2/board/lzf.hpp"
#include "vf2/board/point_import.hpp"

using namespace vf2::board;
using vf2::MapPoint;
using vf2::field::MaterialClass;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// Four points, x y z label; point 2 is a "no return" (NaN) that is dropped.
const char* kAsciiPcd =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 4\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n0 0 0 1\n1 0 0 3\nnan nan nan 2\n0 1 0 2\n";

std::string binary_pcd(const std::vector<std::array<float, 3>>& xyz, const std::vector<std::uint16_t>& labels) {
  std::string b = "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " +
                  std::to_string(xyz.size()) + "\nHEIGHT 1\nPOINTS " + std::to_string(xyz.size()) + "\nDATA binary\n";
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    for (float v : xyz[i]) b.append(reinterpret_cast<const char*>(&v), 4);
    b.append(reinterpret_cast<const char*>(&labels[i]), 2);
  }
  return b;
}

}  // namespace

TEST_CASE("PCD label field: ascii and binary give the classes, non-finite points drop with their label") {
  const ImportedCloud a = import_pcd(kAsciiPcd, "scan.pcd", 1.0, "label");
  REQUIRE(a.points.size() == 3);
  CHECK(a.attribute == std::vector<double>{1, 3, 2});
  CHECK(a.file_index == std::vector<std::uint64_t>{0, 1, 3});
  CHECK(classes_from_labels(a, "scan.pcd", {}) ==
        std::vector<MaterialClass>{MaterialClass::Blast, MaterialClass::Restricted, MaterialClass::Structure});
  const ImportedCloud b = import_pcd(binary_pcd({{0, 0, 0}, {1, 2, 3}}, {3, 1}), "scan.pcd", 1.0, "label");
  CHECK(b.points == std::vector<MapPoint>{{0, 0, 0}, {1, 2, 3}});
  CHECK(classes_from_labels(b, "scan.pcd", {}) == std::vector<MaterialClass>{MaterialClass::Restricted, MaterialClass::Blast});
  // Without the attribute the points are the same (the fast path), and nothing else is read.
  const ImportedCloud plain = import_pcd(binary_pcd({{0, 0, 0}, {1, 2, 3}}, {3, 1}), "scan.pcd");
  CHECK(plain.points == b.points);
  CHECK(plain.attribute.empty());
}

TEST_CASE("PCD binary_compressed label field") {
  // Field-major: all x, all y, all z, all labels (u8).
  std::string raw;
  const float xs[2] = {0.5f, 1.5f}, ys[2] = {0.f, 1.f}, zs[2] = {2.f, 3.f};
  raw.append(reinterpret_cast<const char*>(xs), 8);
  raw.append(reinterpret_cast<const char*>(ys), 8);
  raw.append(reinterpret_cast<const char*>(zs), 8);
  raw.push_back(7);
  raw.push_back(0);
  const std::string packed = lzf_compress(raw);
  std::string b = "VERSION 0.7\nFIELDS x y z class\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(packed.size()), static_cast<std::uint32_t>(raw.size())};
  b.append(reinterpret_cast<const char*>(sizes), 8);
  b += packed;
  const ImportedCloud c = import_pcd(b, "c.pcd", 1.0, "class");
  CHECK(c.attribute == std::vector<double>{7, 0});
  CHECK(classes_from_labels(c, "c.pcd", {{7, MaterialClass::Restricted}, {0, MaterialClass::Blast}}) ==
        std::vector<MaterialClass>{MaterialClass::Restricted, MaterialClass::Blast});
  // Label 7 without a map: the error names file, field, point and value.
  CHECK(error_of([&] { (void)classes_from_labels(c, "c.pcd", {}); }) ==
        "c.pcd: field class: point 0 has label 7, not one of the labels mapped: 0=unknown 1=blast 2=structure "
        "3=restricted (the vf2 class byte) (map it with --label-map VALUE=CLASS)");
}

TEST_CASE("label errors: a missing field lists the fields, an unmapped label names its point in the file") {
  CHECK(error_of([] { (void)import_pcd(kAsciiPcd, "scan.pcd", 1.0, "intensity"); }) ==
        "scan.pcd: line 3: FIELDS has no intensity (the fields are: x y z label)");
  const ImportedCloud a = import_pcd(kAsciiPcd, "scan.pcd", 1.0, "label");
  // Point 3 of the file (the fourth; the third was NaN) carries label 2, which this map does not name.
  CHECK(error_of([&] { (void)classes_from_labels(a, "scan.pcd", {{1, MaterialClass::Blast}, {3, MaterialClass::Restricted}}); }) ==
        "scan.pcd: field label: point 3 has label 2, not one of the labels mapped: 1=blast 3=restricted (map it with "
        "--label-map VALUE=CLASS)");
  CHECK(error_of([] { (void)import_cloud("1 2 3\n", CloudFormat::Xyz, "s.xyz", 1.0, "label"); }) ==
        "s.xyz: XYZ/CSV has no named fields, so no per-point label can be read: use PCD or PLY for labels or intensity");
}

TEST_CASE("PLY label property: ascii and binary") {
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar label\n"
      "end_header\n0 0 0 3\n1 0 0 1\n0 1 0 0\n";
  const ImportedCloud a = import_ply(ascii, "s.ply", 1.0, "label");
  CHECK(classes_from_labels(a, "s.ply", {}) ==
        std::vector<MaterialClass>{MaterialClass::Restricted, MaterialClass::Blast, MaterialClass::Unknown});
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty uchar label\nproperty float y\n"
      "property float z\nend_header\n";
  const float p0[3] = {1, 2, 3}, p1[3] = {4, 5, 6};
  bin.append(reinterpret_cast<const char*>(&p0[0]), 4);
  bin.push_back(2);
  bin.append(reinterpret_cast<const char*>(&p0[1]), 8);
  bin.append(reinterpret_cast<const char*>(&p1[0]), 4);
  bin.push_back(3);
  bin.append(reinterpret_cast<const char*>(&p1[1]), 8);
  const ImportedCloud b = import_ply(bin, "b.ply", 1.0, "label");
  CHECK(b.points == std::vector<MapPoint>{{1, 2, 3}, {4, 5, 6}});
  CHECK(classes_from_labels(b, "b.ply", {}) == std::vector<MaterialClass>{MaterialClass::Structure, MaterialClass::Restricted});
  CHECK(error_of([&] { (void)import_ply(ascii, "s.ply", 1.0, "class"); }) ==
        "s.ply: line 3: the vertex element has no property class (its properties are: x y z label)");
}

TEST_CASE("intensity bands derive classes, the first band wins, none is unknown") {
  ImportedCloud c;
  c.points.assign(5, MapPoint::Zero());
  c.attribute = {0.05, 0.3, 0.6, 0.95, 2.0};
  const std::vector<IntensityBand> bands{{0.1, 0.5, MaterialClass::Structure}, {0.5, 0.9, MaterialClass::Blast},
                                         {0.9, 1.0, MaterialClass::Restricted}, {0.0, 1.0, MaterialClass::Blast}};
  CHECK(classes_from_intensity(c, bands) == std::vector<MaterialClass>{MaterialClass::Blast, MaterialClass::Structure,
                                                                       MaterialClass::Blast, MaterialClass::Restricted,
                                                                       MaterialClass::Unknown});
  CHECK(error_of([&] { (void)classes_from_intensity(c, {{0.5, 0.5, MaterialClass::Blast}}); }) ==
        "intensity band 1 [0.5, 0.5): expected finite bounds with lo < hi");
}

TEST_CASE("classes travel with their points through crop and downsample, restricted wins a voxel") {
  std::vector<MapPoint> pts{{0.01f, 0.01f, 0.01f}, {0.02f, 0.02f, 0.02f}, {0.5f, 0.5f, 0.5f}, {5.f, 5.f, 5.f}};
  std::vector<MaterialClass> cls{MaterialClass::Blast, MaterialClass::Restricted, MaterialClass::Structure, MaterialClass::Blast};
  CHECK(crop_to_box(pts, cls, CropBox{vf2::Vec3::Zero(), vf2::Vec3::Constant(1.0)}) == 1);
  CHECK(cls == std::vector<MaterialClass>{MaterialClass::Blast, MaterialClass::Restricted, MaterialClass::Structure});
  const std::vector<MapPoint> down = voxel_downsample(pts, cls, 0.1);
  REQUIRE(down.size() == 2);
  CHECK(cls == std::vector<MaterialClass>{MaterialClass::Restricted, MaterialClass::Structure});
  CHECK(down == voxel_downsample(std::vector<MapPoint>{{0.01f, 0.01f, 0.01f}, {0.02f, 0.02f, 0.02f}, {0.5f, 0.5f, 0.5f}}, 0.1));
}
