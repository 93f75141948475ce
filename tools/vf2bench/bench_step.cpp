// `vf2bench step [--json] [--quick]`: latency of the full vf2::Controller::step on the default bridge
// scene at 10,000 / 92,841 / 1,000,000 / 10,000,000 points, for four nearest-point methods in the same
// run: brute force, the thesis's voxel index, a nanoflann kd-tree baseline (radius search around samples
// of each capsule axis, then exact distances) and ours (exact branch and bound on the voxel buckets).
//
// This file replaces the global operator new/delete of vf2bench with counting versions (one atomic
// increment each) so that every result can report the allocations made inside the timed ticks.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <time.h>
#include <vector>

#include <nanoflann.hpp>

#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/field/geometry.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/tools/cli_main.hpp"

namespace {
std::atomic<long> g_allocs{0};
}  // namespace

// GCC 12 inlines these replacements into callers and then reports free() of a pointer that "came from
// operator new" (-Wmismatched-new-delete): a false positive, since this operator new is malloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using vf2::Vec3;
using vf2::field::NearestResult;
using vf2::field::OccupancyMap;

// ---- nanoflann baseline (kept out of core/) --------------------------------------------------------
struct CloudAdaptor {
  const vf2::MapPoint* pts = nullptr;
  std::size_t n = 0;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return n; }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::uint32_t>;

// A result set that evaluates the exact segment distance of every point the radius search reports and
// keeps only the best one: no result vector, so no allocation per query.
struct ExactSegmentResult {
  const vf2::MapPoint* pts;
  Vec3 a, ab;
  double len_sq;
  float radius_sq;  // of the ball around the sample (float, as nanoflann compares)
  double best;      // squared segment distance limit / best so far
  bool found = false;
  std::uint32_t index = 0;
  std::uint32_t visited = 0;
  void init() {}
  [[nodiscard]] std::size_t size() const { return found ? 1 : 0; }
  [[nodiscard]] bool full() const { return true; }
  [[nodiscard]] float worstDist() const { return radius_sq; }
  bool addPoint(float dist, std::uint32_t i) {
    if (dist >= radius_sq) return true;
    ++visited;
    const double v = vf2::field::point_segment_distance_sq(pts[i].cast<double>(), a, ab, len_sq);
    if (v < best || (v == best && (!found || i < index))) {
      best = v;
      found = true;
      index = i;
    }
    return true;
  }
};

struct KdContext {
  CloudAdaptor cloud;
  std::unique_ptr<KdTree> tree;
};

NearestResult kd_nearest(const void* ctx, const Vec3& a, const Vec3& b, double radius) {
  const auto& k = *static_cast<const KdContext*>(ctx);
  const Vec3 ab = b - a;
  const double len = ab.norm();
  // Samples every `radius` along the axis; a ball of sqrt(r² + (s/2)²) around each covers the capsule.
  const int n = std::max(1, static_cast<int>(std::ceil(len / radius)));
  const double s = len / n;
  const double ball = std::sqrt(radius * radius + 0.25 * s * s) * (1.0 + 1e-6) + 1e-6;
  ExactSegmentResult res{k.cloud.pts, a, ab, ab.squaredNorm(), static_cast<float>(ball * ball), radius * radius};
  for (int i = 0; i <= n && i <= 4096; ++i) {
    const Vec3 c = a + ab * (static_cast<double>(i) / n);
    const float q[3] = {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())};
    k.tree->findNeighbors(res, q, nanoflann::SearchParams(32, 0.0f, false));
  }
  NearestResult r;
  r.found = res.found;
  r.index = res.index;
  r.visited = res.visited;
  if (r.found) {
    r.point = k.cloud.pts[r.index].cast<double>();
    r.distance = std::sqrt(res.best);
  }
  return r;
}

// ---- the run -----------------------------------------------------------------------------------------
struct Result {
  std::string method;
  std::size_t points = 0;
  int ticks = 0;
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
  long allocs = 0;
  std::uint32_t max_visited = 0;
  std::size_t bound = 0;
};

// The target sweeps the 600 × 300 mm raster on the I-beam web (Fig. 3.26) with the stream normal to it.
vf2::StepInput target_at(int tick) {
  const vf2::scene::BridgeLayout layout;
  vf2::StepInput in;
  in.dt = 0.001;
  in.targets.mode = vf2::TargetMode::PositionOrientation;
  in.targets.direction = Vec3::UnitX();
  const double t = tick * 0.001;
  const double phase = std::fmod(t * 0.05, 1.0);  // a 20 s loop over the raster
  const double y = 0.3 * std::sin(2.0 * vf2::kPi * phase * 3.0);
  const double z = 0.15 * std::cos(2.0 * vf2::kPi * phase);
  in.targets.point = layout.raster_center + Vec3(-0.01, y, z);
  return in;
}

bool g_cpu_time = false;  // --cpu-time: per-thread CPU time instead of wall time (excludes preemption)

double now_us() {
  if (g_cpu_time) {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  }
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Result run(const std::string& method, const OccupancyMap& map, vf2::ControllerConfig cfg, int ticks) {
  vf2::Controller c(cfg);
  for (int k = 0; k < 200; ++k) (void)c.step(target_at(k), &map);  // warm-up: reach the web
  std::vector<double> us(static_cast<std::size_t>(ticks));
  Result r;
  r.method = method;
  r.points = map.size();
  r.ticks = ticks;
  r.bound = c.max_points_per_tick(map);
  const long a0 = g_allocs.load();
  for (int k = 0; k < ticks; ++k) {
    const vf2::StepInput in = target_at(200 + k);
    const double t0 = now_us();
    const auto& o = c.step(in, &map);
    const double t1 = now_us();
    us[static_cast<std::size_t>(k)] = t1 - t0;
    r.max_visited = std::max(r.max_visited, o.points_visited);
  }
  r.allocs = g_allocs.load() - a0;
  const vf2bench::Distribution d = vf2bench::distribution(std::move(us));
  r.max = d.max;
  r.p50 = d.p50;
  r.p99 = d.p99;
  r.p999 = d.p999;
  return r;
}

struct StepOptions {
  bool quick = false;
  std::vector<std::size_t> sizes;  // empty: the default sizes (quick: the first two)
  bool progress = true;            // "generating and indexing..." on stderr
};

// The whole measurement: every size, every method. Returns an error message instead when a map
// cannot be loaded.
std::string measure(const StepOptions& o, std::vector<Result>& results) {
  std::vector<std::size_t> sizes = o.sizes;
  if (sizes.empty()) {
    sizes = {10'000, vf2::scene::kThesisCloudPoints, 1'000'000, 10'000'000};
    if (o.quick) sizes.resize(2);
  }
  const int fast_ticks = o.quick ? 2'000 : 20'000;
  for (std::size_t n : sizes) {
    if (o.progress) std::fprintf(stderr, "vf2bench step: %zu points: generating and indexing...\n", n);
    const auto cloud = vf2::scene::default_bridge_cloud(n, 1);
    vf2::field::MapConfig mc;
    mc.bounds_min = Vec3(-3.0, -3.0, -1.0);
    mc.bounds_max = Vec3(3.0, 3.0, 2.5);
    mc.max_points = n;
    auto map = std::make_unique<OccupancyMap>(mc);
    const auto rep = map->load(cloud);
    if (rep.status != vf2::Status::Ok) return rep.message;
    KdContext kd;
    kd.cloud = CloudAdaptor{map->points().data(), map->size()};
    kd.tree = std::make_unique<KdTree>(3, kd.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    kd.tree->buildIndex();

    vf2::ControllerConfig base;
    const int brute_ticks = std::clamp(static_cast<int>(3e8 / static_cast<double>(n)), 20, fast_ticks);
    {
      vf2::ControllerConfig c = base;
      c.nearest = vf2::NearestMethod::BruteForce;
      results.push_back(run("brute_force", *map, c, o.quick ? std::min(brute_ticks, 500) : brute_ticks));
    }
    {
      vf2::ControllerConfig c = base;
      c.nearest = vf2::NearestMethod::Thesis;
      results.push_back(run("thesis_voxel", *map, c, fast_ticks));
    }
    {
      vf2::ControllerConfig c = base;
      c.nearest = vf2::NearestMethod::External;
      c.external = &kd_nearest;
      c.external_context = &kd;
      results.push_back(run("nanoflann_kdtree", *map, c, fast_ticks));
    }
    results.push_back(run("ours", *map, base, fast_ticks));
  }
  return {};
}

vf2bench::Json results_json(const std::vector<Result>& results) {
  vf2bench::Json rows = vf2bench::Json::array();
  for (const Result& r : results) {
    vf2bench::Json j{{"method", r.method},   {"points", r.points},   {"ticks", r.ticks},
                     {"p50_us", r.p50},      {"p99_us", r.p99},      {"p999_us", r.p999},
                     {"max_us", r.max},      {"allocs", r.allocs},   {"max_visited", r.max_visited}};
    if (r.method == "ours") j["visit_bound"] = r.bound;
    rows.push_back(std::move(j));
  }
  return rows;
}

const Result* find(const std::vector<Result>& results, const std::string& method, std::size_t points) {
  for (const Result& r : results)
    if (r.method == method && r.points == points) return &r;
  return nullptr;
}

// The targets of the step issue (core/README-field.md), for the sizes that were measured.
std::vector<vf2bench::Target> targets(const std::vector<Result>& results) {
  std::vector<vf2bench::Target> t;
  const std::size_t thesis = vf2::scene::kThesisCloudPoints;
  const Result* ours = find(results, "ours", thesis);
  if (ours == nullptr) return t;
  t.push_back({"ours p99.9 at 92,841 points", ours->p999, 20.0, "us", true});
  if (const Result* big = find(results, "ours", 10'000'000)) {
    t.push_back({"ours p50 at 10 M / ours p50 at 92,841", big->p50 / ours->p50, 1.5, "x", true});
    t.push_back({"ours p99 at 10 M / ours p99 at 92,841", big->p99 / ours->p99, 1.5, "x", true});
  }
  if (const Result* brute = find(results, "brute_force", thesis))
    t.push_back({"brute force p50 / ours p50 at 92,841", brute->p50 / ours->p50, 300.0, "x", false});
  if (const Result* kd = find(results, "nanoflann_kdtree", thesis))
    t.push_back({"nanoflann p50 / ours p50 at 92,841", kd->p50 / ours->p50, 3.0, "x", false});
  return t;
}

std::string table_header() {
  return vf2bench::format("%-17s %10s %7s %10s %10s %10s %10s %7s %12s %12s", "method", "points", "ticks", "p50_us",
                          "p99_us", "p99.9_us", "max_us", "allocs", "max_visited", "visit_bound");
}
std::string table_row(const Result& r) {
  return vf2bench::format("%-17s %10zu %7d %10.2f %10.2f %10.2f %10.2f %7ld %12u %12zu", r.method.c_str(), r.points,
                          r.ticks, r.p50, r.p99, r.p999, r.max, r.allocs, r.max_visited,
                          r.method == "ours" ? r.bound : std::size_t{0});
}

int bench_step(int argc, char** argv) {
  CLI::App app{"Full Controller::step latency on the default bridge scene for brute force, the thesis's voxel "
               "index, a nanoflann kd-tree baseline and ours, at 10k / 92,841 / 1M / 10M points.",
               "vf2bench step"};
  bool json = false;
  StepOptions o;
  app.add_flag("--json", json, "print one JSON document (machine, clock, results, targets) instead of the table");
  app.add_flag("--quick", o.quick, "10k and 92,841 points, fewer ticks (for CI)");
  app.add_flag("--cpu-time", g_cpu_time,
               "time each tick with the thread's CPU clock (leaves out preemption by other processes)");
  app.add_option("--sizes", o.sizes, "only these point counts")
      ->delimiter(',')
      ->check(vf2::tools::whole_number<std::size_t>(1, 100'000'000))
      ->type_name("N,N,...");
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;
  o.progress = !json;
  std::vector<Result> results;
  if (const std::string error = measure(o, results); !error.empty()) {
    std::fprintf(stderr, "vf2bench step: %s\n", error.c_str());
    return 1;
  }
  if (json) {
    const vf2bench::Json doc{{"machine", vf2bench::machine_description()},
                             {"clock", g_cpu_time ? "thread_cpu" : "wall"},
                             {"results", results_json(results)},
                             {"targets", vf2bench::to_json(targets(results))}};
    std::printf("%s\n", vf2::tools::json_text(doc, -1).c_str());
  } else {
    std::printf("machine: %s\n", vf2bench::machine_description().c_str());
    std::printf("%s\n", table_header().c_str());
    for (const Result& r : results) std::printf("%s\n", table_row(r).c_str());
    for (const auto& target : targets(results)) std::printf("%s\n", target.describe().c_str());
  }
  return 0;
}

// `vf2bench all`: CPU time per tick (the numbers the READMEs quote: preemption by the other processes
// of a shared machine left out), the default sizes or the quick ones.
vf2bench::Section collect(const vf2bench::SuiteOptions& suite) {
  g_cpu_time = true;
  StepOptions o;
  o.quick = suite.quick;
  o.progress = false;
  std::vector<Result> results;
  if (const std::string error = measure(o, results); !error.empty()) throw std::runtime_error("step: " + error);
  vf2bench::Section s;
  s.results["clock"] = "thread_cpu";
  s.results["rows"] = results_json(results);
  s.targets = targets(results);
  if (suite.quick)
    s.quick_reduces = "10,000 and 92,841 points only (not 1 M, 10 M), 2,000 ticks per method instead of 20,000, "
                      "brute force at most 500 ticks";
  s.summary.push_back(table_header());
  for (const Result& r : results) s.summary.push_back(table_row(r));
  return s;
}

const vf2bench::Registrar registrar{"step", "full Controller::step latency: brute force, thesis voxels, kd-tree, ours",
                                    bench_step, collect, 20};

}  // namespace
