// vf2map: import a scan (PCD, PLY, XYZ/CSV) into the vf2 map file, registered in the robot base frame;
// inspect a map file. Exit codes: 0 ok, 1 failed (bad input, refused), 2 usage error.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "vf2/board/file_system.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/board/point_import.hpp"
#include "vf2/config/validate.hpp"
#include "vf2/core/robot_model.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/tools/cli_main.hpp"
#include "vf2/tools/json_out.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = vf2::tools::kExitUsage;

// Numbers as the user should read them: a float32 coordinate as its shortest decimal (0.1f -> "0.1", never
// 0.100000001); a derived figure rounded to the digits that carry information (sig significant digits).
std::string num(float v) { return vf2::config::echo_number(v); }
std::string sig(double v, int digits) {
  if (v == 0.0 || !std::isfinite(v)) return vf2::config::echo_number(v);
  const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v)))));
  return vf2::config::echo_number(std::round(v * scale) / scale);
}
// A length from float32 coordinates (differences carry float noise): to the 0.1 mm.
std::string metres(double v) { return vf2::config::echo_number(std::round(v * 1e4) / 1e4); }
// A point of the map for a person: to the 0.1 mm, finer than any scan resolves (the JSON keeps the float32).
std::string text_vec(const vf2::MapPoint& p) {
  return "[" + metres(static_cast<double>(p.x())) + ", " + metres(static_cast<double>(p.y())) + ", " +
         metres(static_cast<double>(p.z())) + "]";
}
std::string text_extent(const vf2::MapPoint& lo, const vf2::MapPoint& hi) {
  const vf2::Vec3 e = hi.cast<double>() - lo.cast<double>();
  return "[" + metres(e.x()) + ", " + metres(e.y()) + ", " + metres(e.z()) + "]";
}

using vf2::tools::Json;
// A float32 point as a JSON [x, y, z], each the shortest decimal of its float.
Json json_vec(const vf2::MapPoint& p) {
  return Json::array({vf2::tools::float_value(p.x()), vf2::tools::float_value(p.y()), vf2::tools::float_value(p.z())});
}

struct ImportArgs {
  std::string input;
  std::string output;
  std::string format;  // "" = from the extension
  double scale = 1.0;
  std::vector<double> transform;  // tx ty tz [m] roll pitch yaw [deg]
  std::vector<double> crop;       // xmin ymin zmin xmax ymax zmax [m]
  double reach_m = 0.0;
  std::vector<double> reach_centre = {0.0, 0.0, 0.0};
  double voxel_m = 0.0;
  double index_voxel_m = 0.1;  // the thesis's 100 mm voxels (kDefaultIndexVoxel_m)
  bool force = false;
  bool json = false;
  // Material classes: a label field (values → classes), or an intensity field with bands.
  std::string label_field;
  std::vector<std::string> label_map;       // "VALUE=CLASS"
  std::string intensity_field;
  std::vector<std::string> intensity_bands;  // "LO:HI=CLASS"
};

vf2::field::MaterialClass class_named(const std::string& name, const std::string& option) {
  const auto c = vf2::field::material_class_from_name(name);
  if (!c)
    throw std::invalid_argument(option + ": unknown class \"" + name + "\", expected unknown, blast, structure or restricted");
  return *c;
}
double number_in(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v))
    throw std::invalid_argument(option + ": \"" + text + "\" is not a number");
  return v;
}
std::vector<vf2::board::LabelMapping> parse_label_map(const std::vector<std::string>& entries) {
  std::vector<vf2::board::LabelMapping> out;
  for (const std::string& e : entries) {
    const auto eq = e.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--label-map " + e + ": expected VALUE=CLASS, e.g. 7=restricted");
    out.push_back({number_in(e.substr(0, eq), "--label-map " + e), class_named(e.substr(eq + 1), "--label-map " + e)});
  }
  return out;
}
std::vector<vf2::board::IntensityBand> parse_bands(const std::vector<std::string>& entries) {
  std::vector<vf2::board::IntensityBand> out;
  for (const std::string& e : entries) {
    const auto colon = e.find(':');
    const auto eq = e.find('=');
    if (colon == std::string::npos || eq == std::string::npos || eq < colon)
      throw std::invalid_argument("--intensity-class " + e + ": expected LO:HI=CLASS, e.g. 0.2:0.6=blast");
    out.push_back({number_in(e.substr(0, colon), "--intensity-class " + e),
                   number_in(e.substr(colon + 1, eq - colon - 1), "--intensity-class " + e),
                   class_named(e.substr(eq + 1), "--intensity-class " + e)});
  }
  return out;
}
Json class_json(const std::vector<vf2::field::MaterialClass>& classes) {
  const auto n = vf2::board::class_counts(classes);
  Json j = Json::object();
  for (std::uint8_t c = 0; c < vf2::field::kMaterialClassCount; ++c)
    j[vf2::field::to_string(static_cast<vf2::field::MaterialClass>(c))] = n[c];
  return j;
}
std::string class_text(const std::vector<vf2::field::MaterialClass>& classes) {
  const auto n = vf2::board::class_counts(classes);
  std::string out;
  for (std::uint8_t c = 0; c < vf2::field::kMaterialClassCount; ++c)
    out += (c ? ", " : "") + std::to_string(n[c]) + " " + vf2::field::to_string(static_cast<vf2::field::MaterialClass>(c));
  return out;
}

int run_import(const ImportArgs& a) {
  using namespace vf2::board;
  std::optional<CloudFormat> fmt;
  if (a.format.empty()) {
    fmt = format_from_path(a.input);
    if (!fmt) {
      std::cerr << "vf2map import: cannot tell the format of " << a.input
                << " from its extension (.pcd, .ply, .xyz, .txt, .csv); give --format\n";
      return kExitUsage;
    }
  } else {
    fmt = a.format == "pcd" ? CloudFormat::Pcd : a.format == "ply" ? CloudFormat::Ply : CloudFormat::Xyz;
  }
  PosixFileSystem fs;
  if (!a.force && fs.read(a.output)) {
    std::cerr << "vf2map import: " << a.output << " already exists; use --force to replace it\n";
    return kExitFailed;
  }
  const auto bytes = fs.read(a.input);
  if (!bytes) {
    std::cerr << "vf2map import: " << a.input << ": no such file\n";
    return kExitFailed;
  }
  if (!a.label_field.empty() && !a.intensity_field.empty()) {
    std::cerr << "vf2map import: give --label-field or --intensity-field, not both\n";
    return kExitUsage;
  }
  if (!a.intensity_field.empty() && a.intensity_bands.empty()) {
    std::cerr << "vf2map import: --intensity-field needs at least one --intensity-class LO:HI=CLASS\n";
    return kExitUsage;
  }
  const std::vector<LabelMapping> label_map = parse_label_map(a.label_map);
  const std::vector<IntensityBand> bands = parse_bands(a.intensity_bands);
  const std::string attribute = !a.label_field.empty() ? a.label_field : a.intensity_field;
  ImportedCloud cloud = import_cloud(*bytes, *fmt, a.input, a.scale, attribute);
  const std::size_t read_count = cloud.points.size();
  std::vector<vf2::MapPoint>& pts = cloud.points;
  // Classes before any processing (they travel with their points through crop and downsample).
  std::vector<vf2::field::MaterialClass> classes =
      !a.label_field.empty()       ? classes_from_labels(cloud, a.input, label_map)
      : !a.intensity_field.empty() ? classes_from_intensity(cloud, bands)
                                   : std::vector<vf2::field::MaterialClass>(pts.size(), vf2::field::MaterialClass::Unknown);
  if (!a.transform.empty()) {
    RigidTransform t;
    t.translation_m = vf2::Vec3(a.transform[0], a.transform[1], a.transform[2]);
    t.roll_rad = a.transform[3] * vf2::kDegToRad;
    t.pitch_rad = a.transform[4] * vf2::kDegToRad;
    t.yaw_rad = a.transform[5] * vf2::kDegToRad;
    transform_points(pts, t.pose());
  }
  std::size_t cropped = 0;
  if (!a.crop.empty()) {
    const CropBox box{vf2::Vec3(a.crop[0], a.crop[1], a.crop[2]), vf2::Vec3(a.crop[3], a.crop[4], a.crop[5])};
    if ((box.min.array() > box.max.array()).any()) {
      std::cerr << "vf2map import: --crop: each min must be <= its max\n";
      return kExitUsage;
    }
    cropped += crop_to_box(pts, classes, box);
  }
  if (a.reach_m > 0.0)
    cropped += crop_to_reach(pts, classes, vf2::Vec3(a.reach_centre[0], a.reach_centre[1], a.reach_centre[2]), a.reach_m);
  const std::size_t before_voxel = pts.size();
  if (a.voxel_m > 0.0) pts = voxel_downsample(pts, classes, a.voxel_m);
  if (pts.empty()) {
    std::cerr << "vf2map import: no points left (" << read_count << " read, " << cropped
              << " cropped away): check --transform and --crop/--reach\n";
    return kExitFailed;
  }
  const MapParams params{static_cast<float>(a.voxel_m), static_cast<float>(a.index_voxel_m)};
  write_map_file(a.output, pts, classes, params);
  const MapFile m = read_map_file(a.output);  // what was written is what the daemon will load
  // A millimetre scan imported without --scale is 1000 times too large: warn (stderr, also with --json),
  // measured against the reach of the VM-6083 model from its base (the map is in the base frame).
  vf2::config::MapSummary summary;
  summary.source = a.output;
  summary.point_count = m.points.size();
  summary.bounds_min = m.bounds_min.cast<double>();
  summary.bounds_max = m.bounds_max.cast<double>();
  const auto far = vf2::config::map_scale_warning(summary, vf2::config::arm_reach_m(vf2::thesis_vm6083_model()));
  if (far) std::cerr << "vf2map import: warning: " << *far << (a.scale != 1.0 ? " (--scale " + vf2::config::echo_number(a.scale) + " was given)" : "") << "\n";
  if (a.json) {
    const Json doc{{"input", a.input},
                   {"encoding", cloud.encoding},
                   {"read", read_count},
                   {"dropped_non_finite", cloud.dropped_non_finite},
                   {"cropped", cropped},
                   {"merged_by_voxel", before_voxel - pts.size()},
                   {"points", m.points.size()},
                   {"classes", class_json(m.classes)},
                   {"bounds_min", json_vec(m.bounds_min)},
                   {"bounds_max", json_vec(m.bounds_max)},
                   {"hash", "blake2b-256:" + to_hex(m.hash)},
                   {"output", a.output}};
    std::cout << vf2::tools::json_text(doc) << "\n";
  } else {
    std::cout << a.input << " (" << cloud.encoding << "): " << read_count << " points read";
    if (cloud.dropped_non_finite) std::cout << ", " << cloud.dropped_non_finite << " non-finite dropped";
    if (cropped) std::cout << ", " << cropped << " cropped";
    if (a.voxel_m > 0.0) std::cout << ", downsampled at " << vf2::config::echo_number(a.voxel_m) << " m to " << pts.size();
    std::cout << "\nwrote " << a.output << ": " << m.points.size() << " points (" << class_text(m.classes)
              << "), hash blake2b-256:" << to_hex(m.hash) << "\n";
  }
  return kExitOk;
}

int run_info(const std::string& path, double voxel_m, bool json) {
  using namespace vf2::board;
  const MapFile m = read_map_file(path);
  const double edge = voxel_m > 0.0 ? voxel_m : static_cast<double>(m.params.index_voxel_m);
  const CloudStats s = cloud_stats(m.points, edge);
  const vf2::MapPoint extent = m.bounds_max - m.bounds_min;
  if (json) {
    const Json doc{{"file", path},
                   {"version", m.version},
                   {"points", s.count},
                   {"classes", class_json(m.classes)},
                   {"bounds_min", json_vec(m.bounds_min)},
                   {"bounds_max", json_vec(m.bounds_max)},
                   {"extent", json_vec(extent)},
                   {"box_volume_m3", s.box_volume_m3},
                   {"points_per_m3", s.points_per_m3},
                   {"downsample_voxel_m", vf2::tools::float_value(m.params.downsample_voxel_m)},
                   {"index_voxel_m", vf2::tools::float_value(m.params.index_voxel_m)},
                   {"stats_voxel_m", voxel_m > 0.0 ? voxel_m : vf2::tools::float_value(m.params.index_voxel_m)},
                   {"occupied_voxels", s.occupied_voxels},
                   {"mean_points_per_voxel", s.mean_points_per_voxel},
                   {"max_points_per_voxel", s.max_points_per_voxel},
                   {"hash", "blake2b-256:" + to_hex(m.hash)}};
    std::cout << vf2::tools::json_text(doc) << "\n";
    return kExitOk;
  }
  // One figure per line, the labels in one column; each figure with the digits that carry information.
  auto row = [](const char* label) {
    std::string l = std::string("  ") + label;
    l.resize(22, ' ');
    return l;
  };
  std::cout << path << ": vf2 map version " << m.version << (m.version < kMapVersion ? " (no classes: all unknown)" : "")
            << "\n"
            << row("points") << s.count << "\n"
            << row("classes") << class_text(m.classes) << "\n"
            << row("bounds [m]") << text_vec(m.bounds_min) << " … " << text_vec(m.bounds_max) << "\n"
            << row("extent [m]") << text_extent(m.bounds_min, m.bounds_max) << " (box " << sig(s.box_volume_m3, 3) << " m³)\n"
            << row("density") << sig(s.points_per_m3, 3) << " points/m³ of the bounding box\n"
            << row("stats voxel [m]") << (voxel_m > 0.0 ? vf2::config::echo_number(voxel_m) : num(m.params.index_voxel_m)) << "\n"
            << row("occupied voxels") << s.occupied_voxels << ", " << sig(s.mean_points_per_voxel, 3)
            << " points each on average, at most " << s.max_points_per_voxel << "\n"
            << row("downsampled at [m]")
            << (m.params.downsample_voxel_m > 0.0f ? num(m.params.downsample_voxel_m) : std::string("(not downsampled)")) << "\n"
            << row("index voxel [m]") << num(m.params.index_voxel_m) << "\n"
            << row("hash") << "blake2b-256:" << to_hex(m.hash) << "\n";
  return kExitOk;
}

struct ClassifyArgs {
  std::string input, output;
  std::vector<double> box;      // xmin ymin zmin xmax ymax zmax [m]
  std::vector<double> polygon;  // x1 y1 x2 y2 ... [m], in the xy plane (with --z-range)
  std::vector<double> z_range = {-1e9, 1e9};
  std::string cls;
  std::string only;             // repaint only points of this class ("" = any)
  bool force = false, json = false;
};

// Point in polygon (even-odd rule) in the xy plane.
bool inside_polygon(double x, double y, const std::vector<double>& poly) {
  bool in = false;
  const std::size_t n = poly.size() / 2;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[2 * i], yi = poly[2 * i + 1], xj = poly[2 * j], yj = poly[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

int run_classify(const ClassifyArgs& a) {
  using namespace vf2::board;
  if (a.box.empty() == a.polygon.empty()) {
    std::cerr << "vf2map classify: give exactly one region: --box or --polygon\n";
    return kExitUsage;
  }
  if (!a.polygon.empty() && (a.polygon.size() < 6 || a.polygon.size() % 2 != 0)) {
    std::cerr << "vf2map classify: --polygon needs at least 3 vertices as X Y pairs (" << a.polygon.size() << " numbers given)\n";
    return kExitUsage;
  }
  if (!a.box.empty() && (a.box[0] > a.box[3] || a.box[1] > a.box[4] || a.box[2] > a.box[5])) {
    std::cerr << "vf2map classify: --box: each min must be <= its max\n";
    return kExitUsage;
  }
  if (a.z_range[0] > a.z_range[1]) {
    std::cerr << "vf2map classify: --z-range: min must be <= max\n";
    return kExitUsage;
  }
  const vf2::field::MaterialClass cls = class_named(a.cls, "--class");
  std::optional<vf2::field::MaterialClass> only;
  if (!a.only.empty()) only = class_named(a.only, "--only");
  PosixFileSystem fs;
  if (!a.force && a.output != a.input && fs.read(a.output)) {
    std::cerr << "vf2map classify: " << a.output << " already exists; use --force to replace it\n";
    return kExitFailed;
  }
  MapFile m = read_map_file(a.input);
  std::size_t painted = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const vf2::Vec3 p = m.points[i].cast<double>();
    const bool in = !a.box.empty() ? (p.x() >= a.box[0] && p.y() >= a.box[1] && p.z() >= a.box[2] && p.x() <= a.box[3] &&
                                      p.y() <= a.box[4] && p.z() <= a.box[5])
                                   : (p.z() >= a.z_range[0] && p.z() <= a.z_range[1] && inside_polygon(p.x(), p.y(), a.polygon));
    if (!in || (only && m.classes[i] != *only)) continue;
    if (m.classes[i] != cls) ++painted;
    m.classes[i] = cls;
  }
  write_map_file(a.output, m.points, m.classes, m.params);
  const MapFile back = read_map_file(a.output);
  if (a.json) {
    std::cout << vf2::tools::json_text(Json{{"input", a.input},
                                            {"output", a.output},
                                            {"class", a.cls},
                                            {"painted", painted},
                                            {"classes", class_json(back.classes)},
                                            {"hash", "blake2b-256:" + to_hex(back.hash)}})
              << "\n";
  } else {
    std::cout << a.output << ": " << painted << " points painted " << a.cls << "; " << class_text(back.classes)
              << "; hash blake2b-256:" << to_hex(back.hash) << "\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vf2map — point-cloud import and inspection of vf2 map files"};
  app.require_subcommand(1);
  int exit_code = kExitOk;

  ImportArgs ia;
  auto* imp = app.add_subcommand("import", "Import a PCD / PLY / XYZ / CSV scan into a vf2 map file (robot base frame, metres)");
  imp->add_option("input", ia.input, "Scan file (.pcd ascii/binary/binary_compressed, .ply ascii/binary_little_endian, .xyz/.txt/.csv)")
      ->required();
  imp->add_option("-o,--out", ia.output, "Map file to write (e.g. bridge.vf2map)")->required();
  imp->add_option("--format", ia.format, "Input format when the extension does not tell")->check(CLI::IsMember({"pcd", "ply", "xyz"}));
  imp->add_option("--scale", ia.scale, "Factor from file units to metres (0.001 for a millimetre scan)")
      ->check(CLI::PositiveNumber);
  imp->add_option("--transform", ia.transform,
                  "Registration in the robot base frame: TX TY TZ [m] ROLL PITCH YAW [deg]; "
                  "p_base = Rz(yaw)·Ry(pitch)·Rx(roll)·p_scan + t")
      ->expected(6);
  imp->add_option("--crop", ia.crop, "Keep points inside the box XMIN YMIN ZMIN XMAX YMAX ZMAX [m, base frame]")->expected(6);
  imp->add_option("--reach", ia.reach_m, "Keep points within this distance of the reach centre [m] (the robot's reach)")
      ->check(CLI::PositiveNumber);
  imp->add_option("--reach-centre", ia.reach_centre, "Centre of --reach: X Y Z [m, base frame]")->expected(3);
  imp->add_option("--voxel", ia.voxel_m, "Downsample: one centroid per voxel of this edge [m] (deterministic)")
      ->check(CLI::PositiveNumber);
  imp->add_option("--index-voxel", ia.index_voxel_m, "Voxel edge recorded for the runtime index [m] (default 0.1: the thesis's 100 mm)")
      ->check(CLI::PositiveNumber);
  imp->add_option("--label-field", ia.label_field,
                  "Read material classes from this PCD field / PLY vertex property (e.g. label, class); values 0 unknown, "
                  "1 blast, 2 structure, 3 restricted unless --label-map says otherwise");
  imp->add_option("--label-map", ia.label_map, "VALUE=CLASS (repeatable): what a label value means, e.g. 7=restricted; "
                                               "a label value not mapped is an error");
  imp->add_option("--intensity-field", ia.intensity_field, "Derive classes from this intensity field by --intensity-class bands");
  imp->add_option("--intensity-class", ia.intensity_bands,
                  "LO:HI=CLASS (repeatable): intensity in [LO, HI) is CLASS, the first band wins, none = unknown");
  imp->add_flag("--force", ia.force, "Replace the output file if it exists");
  imp->add_flag("--json", ia.json, "Print the import summary as JSON");
  imp->callback([&] {
    try {
      exit_code = run_import(ia);
    } catch (const std::exception& e) {
      std::cerr << "vf2map import: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });

  std::string info_path;
  double info_voxel = 0.0;
  bool info_json = false;
  auto* info = app.add_subcommand("info", "Show a map file's counts, bounds, density and hash (verifies the whole file)");
  info->add_option("map", info_path, "vf2 map file")->required();
  info->add_option("--voxel", info_voxel, "Voxel edge for the density statistics [m] (default: the map's index voxel)")
      ->check(CLI::PositiveNumber);
  info->add_flag("--json", info_json, "Print as JSON");
  info->callback([&] {
    try {
      exit_code = run_info(info_path, info_voxel, info_json);
    } catch (const std::exception& e) {
      std::cerr << "vf2map info: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });

  ClassifyArgs ca;
  auto* cl = app.add_subcommand("classify", "Paint the points of a box or an xy polygon with a material class (e.g. a cable tray: restricted)");
  cl->add_option("map", ca.input, "vf2 map file to read")->required();
  cl->add_option("-o,--out", ca.output, "Map file to write (may be the input itself)")->required();
  cl->add_option("--class", ca.cls, "unknown, blast, structure or restricted")->required();
  cl->add_option("--box", ca.box, "XMIN YMIN ZMIN XMAX YMAX ZMAX [m, base frame]")->expected(6);
  cl->add_option("--polygon", ca.polygon, "X1 Y1 X2 Y2 X3 Y3 ... [m]: a polygon in the xy plane (even-odd rule)")->expected(-6);
  cl->add_option("--z-range", ca.z_range, "ZMIN ZMAX [m] of --polygon (default: all heights)")->expected(2);
  cl->add_option("--only", ca.only, "Repaint only points of this class");
  cl->add_flag("--force", ca.force, "Replace the output file if it exists");
  cl->add_flag("--json", ca.json, "Print the summary as JSON");
  cl->callback([&] {
    try {
      exit_code = run_classify(ca);
    } catch (const std::exception& e) {
      std::cerr << "vf2map classify: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });

  // gen: the procedural bridge scene (core/include/vf2/core/scene/bridge_scene.hpp) as a map file, for
  // the sim board, commissioning rehearsals and tests. Same (points, seed) -> the same bytes.
  std::size_t gen_points = vf2::scene::kThesisCloudPoints;
  std::uint64_t gen_seed = 1;
  std::string gen_out;
  float gen_index_voxel = vf2::board::kDefaultIndexVoxel_m;
  bool gen_force = false;
  bool gen_json = false;
  auto* gen = app.add_subcommand("gen", "Write the procedural bridge scene (I-beam, deck, channel, pipe, wall, plate) as a vf2 map file");
  gen->add_option("--points", gen_points, "Number of points (default 92841: the thesis's cloud, section 4.4.3)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{50'000'000}));
  gen->add_option("--seed", gen_seed, "Sampling seed (deterministic)");
  gen->add_option("-o,--out", gen_out, "Map file to write")->required();
  gen->add_option("--index-voxel", gen_index_voxel, "Voxel edge recorded for the runtime index [m]")->check(CLI::PositiveNumber);
  bool gen_panel = false;
  std::vector<double> gen_panel_box;
  gen->add_flag("--restricted-panel", gen_panel,
                "Add a plywood panel (restricted) on the I-beam web, 100 mm beside the blasting area (y 0.40-0.80, z 0.72-1.12 m)");
  gen->add_option("--panel", gen_panel_box, "The panel's YMIN YMAX ZMIN ZMAX on the web [m] (implies --restricted-panel)")->expected(4);
  gen->add_flag("--force", gen_force, "Replace the output file if it exists");
  gen->add_flag("--json", gen_json, "Print the summary as JSON");
  gen->callback([&] {
    try {
      if (!gen_force && std::ifstream(gen_out).good()) {
        std::cerr << "vf2map gen: " << gen_out << " exists (use --force to replace it)\n";
        exit_code = kExitFailed;
        return;
      }
      vf2::scene::Scene scene = vf2::scene::default_bridge_scene();
      if (gen_panel || !gen_panel_box.empty()) {
        vf2::scene::RestrictedPanel panel;
        if (!gen_panel_box.empty()) {
          panel.y_min = gen_panel_box[0];
          panel.y_max = gen_panel_box[1];
          panel.z_min = gen_panel_box[2];
          panel.z_max = gen_panel_box[3];
        }
        vf2::scene::add_restricted_panel(scene, panel);
      }
      std::vector<vf2::field::MaterialClass> classes;
      const std::vector<vf2::MapPoint> pts = scene.sample(gen_points, gen_seed, classes);
      vf2::board::MapParams params;
      params.index_voxel_m = gen_index_voxel;
      vf2::board::write_map_file(gen_out, pts, classes, params);
      const vf2::board::MapFile m = vf2::board::read_map_file(gen_out);  // read back: what was written loads
      const std::string hash = "blake2b-256:" + vf2::board::to_hex(m.hash);
      if (gen_json)
        std::cout << vf2::tools::json_text(
                         Json{{"out", gen_out}, {"points", m.points.size()}, {"classes", class_json(m.classes)}, {"seed", gen_seed}, {"hash", hash}})
                  << "\n";
      else
        std::cout << gen_out << ": " << m.points.size() << " points (bridge scene, seed " << gen_seed << "; " << class_text(m.classes) << "), hash " << hash
                  << "\n";
      exit_code = kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "vf2map gen: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });

  if (const auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;  // --help, usage error
  return exit_code;
}
