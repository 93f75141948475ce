// vf2bench mapload: how long a point cloud takes from a file to a usable obstacle map, at 1 M and
// 10 M points (target: under 2 s for 10 M), and how much memory it takes.
//
// The cloud is the procedural bridge scene (vf2::scene::default_bridge_cloud, seed 1), written once
// into a fresh temporary directory in three formats:
//   * scan.pcd     — binary PCD (x y z float32), what scanner software exports;
//   * scan.xyz     — text "x y z" per line, 4 decimals (0.1 mm), the simplest text export;
//   * map.vf2map   — the vf2 map file (boards/common/map_file.hpp), what the board loads at start-up.
// Each repeat, per format: read the whole file (warm page cache: it was just written), import it with
// the strict importer of boards/common (import_pcd / import_xyz / decode_map, which for the map file
// includes the BLAKE2b hash and bounds checks), then build the grid the way the board does
// (bridge_pc.cpp: a default MapConfig sized for the points, OccupancyMap::load: voxel bucketing, the
// bounding-box hierarchy, the visit bound). Times are wall clock, medians over the repeats.
// Memory: the process's peak RSS (VmHWM) during the format's import + build, with the high-water mark
// reset before it (/proc/self/clear_refs 5), next to the RSS before it and the grid's reserved bytes.
#include <fcntl.h>
#include <unistd.h>

#include <charconv>
#include <ctime>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/board/point_import.hpp"
#include "vf2/core/field/occupancy_map.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/tools/cli_main.hpp"

namespace {

constexpr double kTargetSeconds = 2.0;
constexpr std::size_t kTargetPoints = 10'000'000;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// This thread's CPU time (s): on a shared machine the wall time also counts the other processes.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// ---- memory ---------------------------------------------------------------------------------------
// A "VmHWM:" / "VmRSS:" line of /proc/self/status, in KiB; -1 when unavailable.
long status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  const std::size_t len = std::strlen(key);
  for (std::string l; std::getline(in, l);)
    if (l.compare(0, len, key) == 0) return std::atol(l.c_str() + len);
  return -1;
}
// Resets the peak-RSS mark to the current RSS (Linux ≥ 4.0); false when not possible.
bool reset_peak_rss() {
  const int fd = ::open("/proc/self/clear_refs", O_WRONLY);
  if (fd < 0) return false;
  const bool ok = ::write(fd, "5", 1) == 1;
  ::close(fd);
  return ok;
}

// ---- the input files --------------------------------------------------------------------------------
void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("mapload: cannot write " + p.string());
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("mapload: cannot read " + p.string());
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  in.seekg(0, std::ios::beg);
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) throw std::runtime_error("mapload: short read of " + p.string());
  return bytes;
}

std::string pcd_binary(const std::vector<vf2::MapPoint>& pts) {
  std::string out = vf2bench::format(
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
      "COUNT 1 1 1\nWIDTH %zu\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA binary\n",
      pts.size(), pts.size());
  const std::size_t header = out.size();
  out.resize(header + pts.size() * 12);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float xyz[3] = {pts[i].x(), pts[i].y(), pts[i].z()};
    std::memcpy(out.data() + header + i * 12, xyz, 12);  // PCD binary is little-endian, as this host
  }
  return out;
}

std::string xyz_text(const std::vector<vf2::MapPoint>& pts) {
  std::string out;
  out.reserve(pts.size() * 24);
  char buf[64];
  for (const auto& p : pts) {
    char* at = buf;
    for (int k = 0; k < 3; ++k) {
      at = std::to_chars(at, buf + sizeof buf, static_cast<double>(p[k]), std::chars_format::fixed, 4).ptr;
      *at++ = k < 2 ? ' ' : '\n';
    }
    out.append(buf, static_cast<std::size_t>(at - buf));
  }
  return out;
}

// A fresh directory under $TMPDIR (or /tmp), removed when the run ends.
struct TempDir {
  std::filesystem::path path;
  bool keep = false;
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/vf2bench-mapload-XXXXXX";
    if (::mkdtemp(templ.data()) == nullptr)
      throw std::runtime_error("mapload: cannot create a temporary directory " + templ + ": " + std::strerror(errno));
    path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    if (!keep) std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// ---- the measurement -------------------------------------------------------------------------------
enum class Format { PcdBinary, XyzText, Vf2Map };
constexpr Format kFormats[] = {Format::PcdBinary, Format::XyzText, Format::Vf2Map};
const char* format_name(Format f) {
  switch (f) {
    case Format::PcdBinary: return "pcd_binary";
    case Format::XyzText: return "xyz_text";
    case Format::Vf2Map: return "vf2map";
  }
  return "?";
}
const char* file_name(Format f) {
  switch (f) {
    case Format::PcdBinary: return "scan.pcd";
    case Format::XyzText: return "scan.xyz";
    case Format::Vf2Map: return "map.vf2map";
  }
  return "?";
}

struct FormatRun {
  Format format = Format::PcdBinary;
  std::size_t points = 0;
  std::uint64_t file_bytes = 0;
  std::vector<double> read_s, import_s, build_s, total_s;  // wall, one per repeat
  std::vector<double> import_cpu_s, build_cpu_s, total_cpu_s;  // this thread's CPU time
  std::vector<double> construct_s, construct_cpu_s;  // of build: allocating the grid's storage (the rest is load)
  std::size_t accepted = 0, occupied_voxels = 0, max_points_per_query = 0;
  std::size_t grid_reserved_bytes = 0;
  long rss_before_kib = -1, peak_rss_kib = -1;  // of the last repeat
  bool peak_reset = false;
};

struct SizeRun {
  std::size_t points = 0;
  double generate_s = 0, write_s = 0;
  std::vector<FormatRun> formats;
};

std::vector<vf2::MapPoint> import_points(Format f, const std::string& bytes, const std::string& source) {
  switch (f) {
    case Format::PcdBinary: return vf2::board::import_pcd(bytes, source).points;
    case Format::XyzText: return vf2::board::import_xyz(bytes, source).points;
    case Format::Vf2Map: return vf2::board::decode_map(bytes, source).points;
  }
  return {};
}

FormatRun measure_format(Format f, const std::filesystem::path& file, std::size_t points, int repeats) {
  FormatRun r;
  r.format = f;
  r.points = points;
  r.file_bytes = std::filesystem::file_size(file);
  for (int k = 0; k < repeats; ++k) {
    r.rss_before_kib = status_kib("VmRSS:");
    r.peak_reset = reset_peak_rss();
    const double c0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<vf2::MapPoint> pts;
    double read_s = 0;
    {
      const std::string bytes = read_file(file);
      read_s = seconds_since(t0);
      pts = import_points(f, bytes, file.filename().string());
    }  // the file bytes are released before the grid is built, as vf2map/vf2d do
    const double import_s = seconds_since(t0);
    const double c1 = thread_cpu_s();
    const auto t1 = std::chrono::steady_clock::now();
    // As the board (boards/bridge_pc): the default grid bounds, capacity for the points.
    vf2::field::MapConfig mc;
    mc.max_points = pts.size() + 16;
    auto map = std::make_unique<vf2::field::OccupancyMap>(mc);
    r.construct_s.push_back(seconds_since(t1));
    r.construct_cpu_s.push_back(thread_cpu_s() - c1);
    const vf2::field::LoadReport rep = map->load(pts);
    const double build_s = seconds_since(t1);
    const double c2 = thread_cpu_s();
    if (rep.status != vf2::Status::Ok) throw std::runtime_error("mapload: " + rep.message);
    r.peak_rss_kib = status_kib("VmHWM:");
    r.read_s.push_back(read_s);
    r.import_s.push_back(import_s);
    r.build_s.push_back(build_s);
    r.total_s.push_back(import_s + build_s);
    r.import_cpu_s.push_back(c1 - c0);
    r.build_cpu_s.push_back(c2 - c1);
    r.total_cpu_s.push_back(c2 - c0);
    r.accepted = rep.accepted;
    r.occupied_voxels = map->occupied_voxels();
    r.max_points_per_query = map->max_points_per_query();
    r.grid_reserved_bytes = map->reserved_bytes();
  }
  return r;
}

struct MaploadOptions {
  std::vector<std::size_t> sizes;  // empty: defaults
  int repeats = 0;                 // 0: default
  bool quick = false;
  bool progress = true;
  bool keep = false;
};

std::vector<std::size_t> sizes_of(const MaploadOptions& o) {
  if (!o.sizes.empty()) return o.sizes;
  if (o.quick) return {100'000, 1'000'000};
  return {1'000'000, 10'000'000};
}
int repeats_of(const MaploadOptions& o) { return o.repeats > 0 ? o.repeats : (o.quick ? 2 : 5); }

std::vector<SizeRun> measure(const MaploadOptions& o) {
  std::vector<SizeRun> runs;
  TempDir dir;
  dir.keep = o.keep;
  if (o.keep) std::fprintf(stderr, "vf2bench mapload: files kept in %s\n", dir.path.c_str());
  for (std::size_t n : sizes_of(o)) {
    SizeRun s;
    s.points = n;
    if (o.progress) std::fprintf(stderr, "vf2bench mapload: %zu points: generating and writing...\n", n);
    auto t0 = std::chrono::steady_clock::now();
    {
      const std::vector<vf2::MapPoint> cloud = vf2::scene::default_bridge_cloud(n, 1);
      s.generate_s = seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      write_file(dir.path / file_name(Format::PcdBinary), pcd_binary(cloud));
      write_file(dir.path / file_name(Format::XyzText), xyz_text(cloud));
      write_file(dir.path / file_name(Format::Vf2Map), vf2::board::encode_map(cloud, vf2::board::MapParams{}));
      s.write_s = seconds_since(t0);
    }
    for (Format f : kFormats) {
      if (o.progress) std::fprintf(stderr, "vf2bench mapload: %zu points: %s x %d...\n", n, format_name(f), repeats_of(o));
      s.formats.push_back(measure_format(f, dir.path / file_name(f), n, repeats_of(o)));
    }
    runs.push_back(std::move(s));
  }
  return runs;
}

double mib(double bytes) { return bytes / (1024.0 * 1024.0); }

vf2bench::Section section(const std::vector<SizeRun>& runs, const MaploadOptions& o) {
  vf2bench::Section s;
  s.results["repeats"] = repeats_of(o);
  s.results["target_s"] = kTargetSeconds;
  s.results["target_points"] = kTargetPoints;
  vf2bench::Json rows = vf2bench::Json::array();
  s.summary.push_back("wall s (median; read is part of import, alloc part of build), CPU s of this thread "
                      "(median), memory of the last repeat:");
  s.summary.push_back(vf2bench::format("%-11s %9s %8s %7s %7s %7s %7s %7s %7s %7s %7s %7s %8s %8s", "format",
                                       "points", "file_MiB", "read", "import", "alloc", "build", "total", "cpu_imp",
                                       "cpu_alc", "cpu_bld", "cpu_tot", "peak_MiB", "grid_MiB"));
  for (const SizeRun& sr : runs) {
    for (const FormatRun& f : sr.formats) {
      rows.push_back(vf2bench::Json{{"format", format_name(f.format)},
                                    {"points", f.points},
                                    {"file_bytes", f.file_bytes},
                                    {"generate_s", sr.generate_s},
                                    {"read_s_median", vf2bench::median(f.read_s)},
                                    {"import_s_median", vf2bench::median(f.import_s)},
                                    {"build_s_median", vf2bench::median(f.build_s)},
                                    {"construct_s_median", vf2bench::median(f.construct_s)},
                                    {"total_s_median", vf2bench::median(f.total_s)},
                                    {"import_cpu_s_median", vf2bench::median(f.import_cpu_s)},
                                    {"build_cpu_s_median", vf2bench::median(f.build_cpu_s)},
                                    {"construct_cpu_s_median", vf2bench::median(f.construct_cpu_s)},
                                    {"total_cpu_s_median", vf2bench::median(f.total_cpu_s)},
                                    {"total_s_per_repeat", f.total_s},
                                    {"points_in_grid", f.accepted},
                                    {"occupied_voxels", f.occupied_voxels},
                                    {"max_points_per_query", f.max_points_per_query},
                                    {"grid_reserved_bytes", f.grid_reserved_bytes},
                                    {"rss_before_kib", f.rss_before_kib},
                                    {"peak_rss_kib", f.peak_rss_kib},
                                    {"peak_rss_was_reset", f.peak_reset}});
      s.summary.push_back(vf2bench::format(
          "%-11s %9zu %8.1f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %8.1f %8.1f", format_name(f.format),
          f.points, mib(static_cast<double>(f.file_bytes)), vf2bench::median(f.read_s), vf2bench::median(f.import_s),
          vf2bench::median(f.construct_s), vf2bench::median(f.build_s), vf2bench::median(f.total_s),
          vf2bench::median(f.import_cpu_s), vf2bench::median(f.construct_cpu_s), vf2bench::median(f.build_cpu_s),
          vf2bench::median(f.total_cpu_s),
          static_cast<double>(f.peak_rss_kib) / 1024.0, mib(static_cast<double>(f.grid_reserved_bytes))));
      if (f.points == kTargetPoints) {
        s.targets.push_back({std::string("10 M points file -> grid, wall, ") + format_name(f.format),
                             vf2bench::median(f.total_s), kTargetSeconds, "s", true});
        s.targets.push_back({std::string("10 M points file -> grid, CPU, ") + format_name(f.format),
                             vf2bench::median(f.total_cpu_s), kTargetSeconds, "s", true});
      }
    }
  }
  s.results["rows"] = std::move(rows);
  if (s.targets.empty())
    s.summary.push_back("(the 10 M points target is not evaluated at these sizes)");
  if (o.quick)
    s.quick_reduces = "100,000 and 1,000,000 points instead of 1 M and 10 M, 2 repeats instead of 5 (so the "
                      "10 M target is not evaluated)";
  return s;
}

int run_mapload(int argc, char** argv) {
  CLI::App app{"Writes the bridge scene at each size as binary PCD, XYZ text and a vf2 map file into a fresh "
               "temporary directory, then per format: read + import + grid build (as the board), median wall time "
               "of the repeats, peak RSS and grid bytes. Target: 10 M points under 2 s.",
               "vf2bench mapload"};
  MaploadOptions o;
  bool json = false;
  app.add_flag("--quick", o.quick, "100,000 and 1,000,000 points, 2 repeats");
  app.add_flag("--json", json, "print one JSON document (machine, results, targets) instead of the table");
  app.add_option("--sizes", o.sizes, "point counts (default 1,000,000 and 10,000,000)")
      ->delimiter(',')
      ->check(vf2::tools::whole_number<std::size_t>(1, 100'000'000))
      ->type_name("N,N,...");
  app.add_option("--repeats", o.repeats, "repeats per format (default 5, --quick 2)")
      ->check(vf2::tools::whole_number(1, 1000))
      ->type_name("R");
  app.add_flag("--keep", o.keep, "keep the written files (their directory is printed)");
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;
  o.progress = !json;
  try {
    const vf2bench::Section s = section(measure(o), o);
    if (json) {
      const vf2bench::Json doc{{"machine", vf2bench::machine_description()},
                               {"results", s.results},
                               {"targets", vf2bench::to_json(s.targets)}};
      std::printf("%s\n", vf2::tools::json_text(doc).c_str());
    } else {
      std::printf("machine: %s\n", vf2bench::machine_description().c_str());
      for (const auto& l : s.summary) std::printf("%s\n", l.c_str());
      for (const auto& target : s.targets) std::printf("%s\n", target.describe().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vf2bench mapload: %s\n", e.what());
    return 1;
  }
  return 0;
}

vf2bench::Section collect(const vf2bench::SuiteOptions& suite) {
  MaploadOptions o;
  o.quick = suite.quick;
  o.progress = false;
  return section(measure(o), o);
}

const vf2bench::Registrar kMaploadRegistrar{
    "mapload", "point cloud file -> obstacle map: import + grid build at 1 M / 10 M points, peak memory",
    run_mapload, collect, 50};

}  // namespace
