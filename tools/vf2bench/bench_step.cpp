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
#include <limits>
#include <memory>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <sys/resource.h>
#include <time.h>
#include <vector>

#include <nanoflann.hpp>

#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/field/geometry.hpp"
#include "vf2/core/kinematics.hpp"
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

// A result set that evaluates the exact segment distance of every point the ball searches report and
// keeps only the best one: no result vector, so no allocation per query. The ball SHRINKS with the best
// distance found so far, as a fair kd-tree baseline would: a point p nearer to the segment than √best has
// its closest axis point q within s/2 of some sample c (samples every s along the axis), and p − q ⊥ axis
// (or q = an end, which is a sample), so ‖p − c‖² ≤ best + s²/4. nanoflann prunes subtrees with
// worstDist(), so every search after the first improvement visits less.
struct ExactSegmentResult {
  const vf2::MapPoint* pts;
  Vec3 a, ab;
  double len_sq;
  double quarter_s_sq;  // (s/2)²
  double best;          // squared segment distance: the limit, then the best so far
  bool found = false;
  std::uint32_t index = 0;
  std::uint32_t visited = 0;
  float ball_sq = 0.0f;  // float, as nanoflann compares; grown by 10 µm for the float query and distances
  void update_ball() {
    const double r = std::sqrt(best + quarter_s_sq) + 1e-5;
    ball_sq = static_cast<float>(r * r);
  }
  void init() {}
  [[nodiscard]] std::size_t size() const { return found ? 1 : 0; }
  [[nodiscard]] bool full() const { return true; }
  [[nodiscard]] float worstDist() const { return ball_sq; }
  bool addPoint(float dist, std::uint32_t i) {
    if (dist > ball_sq) return true;
    ++visited;
    const double v = vf2::field::point_segment_distance_sq(pts[i].cast<double>(), a, ab, len_sq);
    if (v < best || (v == best && (!found || i < index))) {
      best = v;
      found = true;
      index = i;
      update_ball();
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
  // Samples every ≤ radius along the axis; a ball of √(best + (s/2)²) around each covers the capsule.
  const int n = std::max(1, static_cast<int>(std::ceil(len / radius)));
  const double s = len / n;
  ExactSegmentResult res{k.cloud.pts, a, ab, ab.squaredNorm(), 0.25 * s * s, radius * radius};
  res.update_ball();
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
// One row: a distribution of per-tick times beside the per-tick work (points whose distance was
// evaluated, hierarchy nodes visited), so that a slow tick can be told apart as "more work" (algorithmic)
// or "the same work, slower" (the machine). `slow_*` is the mean work of the ticks at or above p99.9.
struct Result {
  std::string kind;  // "step" (whole Controller::step), "replay" or "random" (the nearest queries alone)
  std::string method;
  std::size_t points = 0;
  int ticks = 0;
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
  long allocs = 0;
  std::uint32_t max_visited = 0;
  double p50_visited = 0, p999_visited = 0, slow_visited = 0;
  std::uint32_t max_nodes = 0;
  double p50_nodes = 0, p999_nodes = 0, slow_nodes = 0;
  std::size_t bound = 0;  // ours: points one tick can visit at most (Controller::max_points_per_tick)
  long mismatches = -1;   // replay/random: answers differing from ours (index or distance bits); -1 = not compared
  long preempted = 0;     // replay/random: ticks left out of the times (the thread was switched out)
  std::string clock;      // replay/random: "wall" (ticks switched out left out) or "thread_cpu" (brute force)
  // step/floor rows: the tails told apart (see TailWitness).
  bool has_tail = false;
  double wall_p50 = 0, wall_p99 = 0, wall_p999 = 0;  // the vDSO monotonic clock, read tight around the step
  double cpu_p50 = 0, cpu_p99 = 0, cpu_p999 = 0;     // thread CPU clock, read around the wall readings, minus its cost
  long switched_ticks = 0;  // ticks during which the thread was switched out (getrusage: nvcsw + nivcsw rose)
  long lost_ticks = 0;      // ticks whose wall time exceeds the enclosing CPU time by > kLostUs (steal, interrupts)
  double quiet_p999 = 0;    // p99.9 of the row's clock over the ticks neither switched nor lost
  long tail_ticks = 0;      // ticks at or above the row's p99.9
  long tail_machine = 0;    // of those: switched or lost (the machine's)
  long tail_more_work = 0;  // of those: more work than the row's p99 of points visited or of nodes (algorithmic)
  double tail_cpu_over_wall = 0;  // of those: median of cpu / wall (≈ 1: the thread ran the whole tick)
  // The same tick re-timed: a copy of the controller taken before the tick steps again with the same input
  // right after (same work, bit-identical answer, warm caches).
  long tail_retime_ordinary = 0;  // tail ticks whose re-time is below the row's p99: the first timing was transient
  double tail_retime_p50 = 0;     // median re-time of the tail ticks (row's clock)
  double retime_p50 = 0;          // median re-time of all ticks
  long retime_mismatches = 0;     // ticks whose re-run gave other joint bits (0: the step is deterministic)
};

// A tick counts as "lost" when its wall time exceeds the CPU time the thread had around it by more than this:
// the thread was off its CPU (the hypervisor's steal, an interrupt accounted elsewhere, a switch).
constexpr double kLostUs = 1.0;

void summarise(Result& r, std::vector<double> us, const std::vector<std::uint32_t>& visited,
               const std::vector<std::uint32_t>& nodes) {
  r.ticks = static_cast<int>(us.size());
  std::vector<double> v(visited.begin(), visited.end()), n(nodes.begin(), nodes.end());
  const vf2bench::Distribution dv = vf2bench::distribution(v);
  const vf2bench::Distribution dn = vf2bench::distribution(n);
  r.max_visited = static_cast<std::uint32_t>(dv.max);
  r.p50_visited = dv.p50;
  r.p999_visited = dv.p999;
  r.max_nodes = static_cast<std::uint32_t>(dn.max);
  r.p50_nodes = dn.p50;
  r.p999_nodes = dn.p999;
  const vf2bench::Distribution d = vf2bench::distribution(us);
  r.max = d.max;
  r.p50 = d.p50;
  r.p99 = d.p99;
  r.p999 = d.p999;
  double sv = 0, sn = 0;
  int k = 0;
  for (std::size_t i = 0; i < us.size(); ++i)
    if (us[i] >= d.p999) {
      sv += visited[i];
      sn += nodes[i];
      ++k;
    }
  r.slow_visited = k > 0 ? sv / k : 0;
  r.slow_nodes = k > 0 ? sn / k : 0;
}

// The step rows' tail witness: per tick, beside its time and work, the wall time (tight), the thread's CPU
// time around it and the switches. A tail tick with the median's work that was switched out or lost wall
// time is the machine's; one with more work than p99 is the algorithm's.
struct TailWitness {
  std::vector<double> wall, cpu;
  std::vector<std::uint8_t> switched;
  std::vector<double> retime;  // the same tick stepped again from a copy, the row's clock
  long retime_mismatches = 0;
};

void summarise_tail(Result& r, const std::vector<double>& us, const TailWitness& w,
                    const std::vector<std::uint32_t>& visited, const std::vector<std::uint32_t>& nodes) {
  r.has_tail = true;
  const vf2bench::Distribution dw = vf2bench::distribution(w.wall);
  const vf2bench::Distribution dc = vf2bench::distribution(w.cpu);
  r.wall_p50 = dw.p50;
  r.wall_p99 = dw.p99;
  r.wall_p999 = dw.p999;
  r.cpu_p50 = dc.p50;
  r.cpu_p99 = dc.p99;
  r.cpu_p999 = dc.p999;
  std::vector<double> v(visited.begin(), visited.end()), n(nodes.begin(), nodes.end());
  const double v99 = vf2bench::distribution(v).p99, n99 = vf2bench::distribution(n).p99;
  const double p999 = vf2bench::distribution(us).p999;
  const double p99 = vf2bench::distribution(us).p99;
  std::vector<double> quiet, ratio, tail_retime;
  r.retime_p50 = vf2bench::median(w.retime);
  r.retime_mismatches = w.retime_mismatches;
  for (std::size_t i = 0; i < us.size(); ++i) {
    const bool lost = w.wall[i] > w.cpu[i] + kLostUs;
    const bool machine = w.switched[i] != 0 || lost;
    r.switched_ticks += w.switched[i] != 0 ? 1 : 0;
    r.lost_ticks += lost ? 1 : 0;
    if (!machine) quiet.push_back(us[i]);
    if (us[i] >= p999) {
      ++r.tail_ticks;
      r.tail_machine += machine ? 1 : 0;
      r.tail_more_work += (visited[i] > v99 || nodes[i] > n99) ? 1 : 0;
      if (w.wall[i] > 0) ratio.push_back(w.cpu[i] / w.wall[i]);
      tail_retime.push_back(w.retime[i]);
      r.tail_retime_ordinary += w.retime[i] < p99 ? 1 : 0;
    }
  }
  r.quiet_p999 = quiet.empty() ? 0 : vf2bench::distribution(quiet).p999;
  r.tail_cpu_over_wall = ratio.empty() ? 0 : vf2bench::median(ratio);
  r.tail_retime_p50 = tail_retime.empty() ? 0 : vf2bench::median(tail_retime);
}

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

double cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// The queries alone take a few µs per tick, and reading the thread CPU clock costs ~1.4 µs on this VM
// (a system call under the hypervisor), so they are timed with the monotonic wall clock (vDSO, tens of ns):
// preemption then shows in their tails only, never in p50/p99 of thousands of ticks in a row.
double wall_us() {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Context switches of this thread so far, voluntary and involuntary (getrusage RUSAGE_THREAD).
long all_switches() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_nivcsw + u.ru_nvcsw;
}

// Involuntary context switches of this thread so far (getrusage RUSAGE_THREAD).
long involuntary_switches() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_nivcsw;
}

// A clock's own cost: the median of 2,001 back-to-back readings (inside every per-tick time it gives).
double clock_overhead_us(double (*clock)()) {
  std::vector<double> d(2001);
  for (double& x : d) {
    const double t0 = clock();
    x = clock() - t0;
  }
  return vf2bench::median(std::move(d));
}

// The cost of one thread-CPU-clock reading as it sits inside an interval (median of back-to-back pairs),
// subtracted from the step rows' CPU times; measured once by measure().
double g_cpu_clock_overhead_us = 0;

// The nearest-point queries of one tick (SSB capsules of the environment), as the controller made them.
struct Query {
  Vec3 a, b;
  double radius;
  int capsule;
};
constexpr int kMaxQueries = static_cast<int>(vf2::field::kMaxCapsules);
struct TickQueries {
  std::array<Query, vf2::field::kMaxCapsules> q{};
  int n = 0;
};

Result run_step(const std::string& method, const OccupancyMap& map, vf2::ControllerConfig cfg, int ticks,
                std::vector<TickQueries>* record) {
  vf2::Controller c(cfg);
  for (int k = 0; k < 200; ++k) (void)c.step(target_at(k), &map);  // warm-up: reach the web
  std::vector<double> us(static_cast<std::size_t>(ticks));
  std::vector<std::uint32_t> visited(us.size()), nodes(us.size());
  TailWitness witness{std::vector<double>(us.size()), std::vector<double>(us.size()), std::vector<std::uint8_t>(us.size()),
                      std::vector<double>(us.size()), 0};
  vf2::Controller twin = c;  // Controller holds no heap: copying it allocates nothing
  Result r;
  r.kind = "step";
  r.method = method;
  r.points = map.size();
  r.bound = c.max_points_per_tick(map);
  if (record != nullptr) record->assign(us.size(), TickQueries{});
  const auto& caps = cfg.capsules;
  const long a0 = g_allocs.load();
  for (int k = 0; k < ticks; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const vf2::StepInput in = target_at(200 + k);
    if (record != nullptr) {  // the axes the step will query (FK of the current q); radius after the step
      TickQueries& t = (*record)[kk];
      for (int i = 0; i < caps.count; ++i) {
        const auto& cs = caps.capsules[static_cast<std::size_t>(i)];
        if (!cs.environment || cs.shape != vf2::field::FieldShape::SweptSphere) continue;
        Query& q = t.q[static_cast<std::size_t>(t.n++)];
        c.capsule_axis(i, q.a, q.b);
        q.capsule = i;
      }
    }
    // The wall clock (vDSO, tens of ns) is read tight around the step; the thread CPU clock (a system call
    // here, ~0.7 µs) and the switch count outside it, so their cost is not inside the wall time, and the CPU
    // interval encloses the wall interval: cpu < wall means the thread was off its CPU during the tick.
    twin = c;  // the state before this tick, for the re-time below
    const long sw0 = all_switches();
    const double c0 = cpu_us();
    const double w0 = wall_us();
    const auto& o = c.step(in, &map);
    const double w1 = wall_us();
    const double c1 = cpu_us();
    const long sw1 = all_switches();
    witness.wall[kk] = w1 - w0;
    witness.cpu[kk] = std::max(0.0, c1 - c0 - g_cpu_clock_overhead_us);
    witness.switched[kk] = sw1 != sw0 ? 1 : 0;
    us[kk] = g_cpu_time ? witness.cpu[kk] : witness.wall[kk];
    {  // the same tick again: same state, same input, so the same work and the same answer
      const double rc0 = cpu_us();
      const double rw0 = wall_us();
      const auto& o2 = twin.step(in, &map);
      const double rw1 = wall_us();
      const double rc1 = cpu_us();
      witness.retime[kk] = g_cpu_time ? std::max(0.0, rc1 - rc0 - g_cpu_clock_overhead_us) : rw1 - rw0;
      if (std::memcmp(o2.q.data(), o.q.data(), sizeof(double) * static_cast<std::size_t>(o.q.size())) != 0)
        ++witness.retime_mismatches;
    }
    visited[kk] = o.points_visited;
    nodes[kk] = o.nodes_visited;
    if (record != nullptr)
      for (int j = 0; j < (*record)[kk].n; ++j) {
        Query& q = (*record)[kk].q[static_cast<std::size_t>(j)];
        q.radius = caps.capsules[static_cast<std::size_t>(q.capsule)].radius + o.er[static_cast<std::size_t>(q.capsule)];
      }
  }
  r.allocs = g_allocs.load() - a0;
  summarise_tail(r, us, witness, visited, nodes);
  summarise(r, std::move(us), visited, nodes);
  return r;
}

enum class Method { Ours, OursNoHint, Kd, Brute };

// The queries alone, tick by tick (ours carries each capsule's last answer as its hint, as the controller
// does; random poses have no previous tick, so no hint). Every answer is compared with `reference`
// (ours' answers) when given: index and distance bits.
Result run_queries(const std::string& kind, const std::string& method_name, Method method, const OccupancyMap& map,
                   const KdContext& kd, const std::vector<TickQueries>& ticks, std::size_t count,
                   std::vector<NearestResult>* answers, const std::vector<NearestResult>* reference) {
  count = std::min(count, ticks.size());
  std::vector<double> us(count);
  std::vector<std::uint32_t> visited(count), nodes(count);
  std::array<std::uint32_t, vf2::field::kMaxCapsules> hint{};
  hint.fill(vf2::field::kNoHint);
  if (answers != nullptr) answers->assign(count * vf2::field::kMaxCapsules, NearestResult{});
  std::array<NearestResult, vf2::field::kMaxCapsules> out{};
  Result r;
  r.kind = kind;
  r.method = method_name;
  r.points = map.size();
  long mism = 0;
  // Brute force takes milliseconds per tick, longer than a time slice here: nearly every tick is switched
  // out once, so it is timed with the thread CPU clock instead (its ~1.3 µs per reading is noise there).
  const bool cpu_clock = method == Method::Brute;
  r.clock = cpu_clock ? "thread_cpu" : "wall";
  std::vector<char> switched(count, 0);
  const long a0 = g_allocs.load();
  for (std::size_t k = 0; k < count; ++k) {
    const TickQueries& t = ticks[k];
    const long cs0 = involuntary_switches();  // outside the timed interval
    const double t0 = cpu_clock ? cpu_us() : wall_us();
    for (int j = 0; j < t.n; ++j) {
      const Query& q = t.q[static_cast<std::size_t>(j)];
      const auto jj = static_cast<std::size_t>(j);
      switch (method) {
        case Method::Ours: out[jj] = map.nearest(q.a, q.b, q.radius, hint[jj]); break;
        case Method::OursNoHint: out[jj] = map.nearest(q.a, q.b, q.radius); break;
        case Method::Kd: out[jj] = kd_nearest(&kd, q.a, q.b, q.radius); break;
        case Method::Brute: out[jj] = map.nearest_brute_force(q.a, q.b, q.radius); break;
      }
      hint[jj] = out[jj].found ? out[jj].index : vf2::field::kNoHint;
    }
    const double t1 = cpu_clock ? cpu_us() : wall_us();
    us[k] = t1 - t0;
    switched[k] = !cpu_clock && involuntary_switches() != cs0 ? 1 : 0;
    std::uint32_t v = 0, n = 0;
    for (int j = 0; j < t.n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      v += out[jj].visited;
      n += out[jj].nodes;
      const std::size_t slot = k * vf2::field::kMaxCapsules + jj;
      if (answers != nullptr) (*answers)[slot] = out[jj];
      if (reference != nullptr) {
        const NearestResult& ref = (*reference)[slot];
        if (ref.found != out[jj].found || (ref.found && (ref.index != out[jj].index || ref.distance != out[jj].distance)))
          ++mism;
      }
    }
    visited[k] = v;
    nodes[k] = n;
  }
  r.allocs = g_allocs.load() - a0;
  if (reference != nullptr) r.mismatches = mism;
  // The ticks during which the thread was switched out (another process took the core: wall time then
  // includes its time slice) are left out of the times and counted; the work maximum covers every tick.
  const std::uint32_t all_max_visited = visited.empty() ? 0 : *std::max_element(visited.begin(), visited.end());
  const std::uint32_t all_max_nodes = nodes.empty() ? 0 : *std::max_element(nodes.begin(), nodes.end());
  std::vector<double> kept_us;
  std::vector<std::uint32_t> kept_visited, kept_nodes;
  for (std::size_t k = 0; k < count; ++k) {
    if (switched[k] != 0) {
      ++r.preempted;
      continue;
    }
    kept_us.push_back(us[k]);
    kept_visited.push_back(visited[k]);
    kept_nodes.push_back(nodes[k]);
  }
  if (kept_us.empty()) {  // every tick was switched out: nothing measured, said so by ticks = 0
    kept_us.push_back(std::numeric_limits<double>::quiet_NaN());
    kept_visited.push_back(0);
    kept_nodes.push_back(0);
  }
  summarise(r, std::move(kept_us), kept_visited, kept_nodes);
  r.ticks = static_cast<int>(count) - static_cast<int>(r.preempted);
  r.max_visited = all_max_visited;
  r.max_nodes = all_max_nodes;
  return r;
}

// Random poses: every joint uniform within its limits, every SSB environment capsule queried with its
// largest influence radius (r_c + Er_max: the worst case the bound is for).
std::vector<TickQueries> random_poses(const vf2::ControllerConfig& cfg, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };  // [0, 1)
  const vf2::Controller c(cfg);
  const double er_max = cfg.vf2.er.mode == vf2::field::ErMode::Fixed ? cfg.vf2.er.er_fixed : cfg.vf2.er.er_max;
  std::vector<TickQueries> out(static_cast<std::size_t>(n));
  vf2::FrameSet fk{};
  for (TickQueries& t : out) {
    vf2::JointVec q;
    for (int j = 0; j < vf2::kJoints; ++j) {
      const auto& js = cfg.model.joints[static_cast<std::size_t>(j)];
      q[j] = js.min + (js.max - js.min) * uniform();
    }
    (void)vf2::forward_kinematics(cfg.model, q, fk);
    for (int i = 0; i < cfg.capsules.count; ++i) {
      const auto& cs = cfg.capsules.capsules[static_cast<std::size_t>(i)];
      if (!cs.environment || cs.shape != vf2::field::FieldShape::SweptSphere) continue;
      Query& qq = t.q[static_cast<std::size_t>(t.n++)];
      qq.a = fk[cs.frame_a].apply(cs.local_a);
      qq.b = fk[cs.frame_b].apply(cs.local_b);
      qq.radius = cs.radius + er_max;
      qq.capsule = i;
    }
  }
  return out;
}

// A search for the costliest query of one capsule (an observation, not a proof): from the `seeds`
// random-pose queries of that capsule that visited the most points, climb — move the axis' midpoint by up
// to `step` and turn it by up to step/L radians, keep the change when ours (no hint) visits more points,
// halve the step after 40 rejections in a row. The axis keeps its length and radius and stays in the
// capsule's reach box (Controller::reach_box), the region its load-time bound covers. Random poses seldom
// put an axis parallel to a surface at the distance where a query costs most; this does.
std::uint32_t search_worst(const OccupancyMap& map, const std::vector<Query>& from, const Vec3& reach_lo,
                           const Vec3& reach_hi, int seeds, int iterations, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::pair<std::uint32_t, std::size_t>> order;
  for (std::size_t i = 0; i < from.size(); ++i)
    order.emplace_back(map.nearest(from[i].a, from[i].b, from[i].radius).visited, i);
  std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::uint32_t worst = order.empty() ? 0 : order.front().first;
  auto inside = [&](const Vec3& p) {
    return (p.array() >= reach_lo.array()).all() && (p.array() <= reach_hi.array()).all();
  };
  for (int s = 0; s < seeds && static_cast<std::size_t>(s) < order.size(); ++s) {
    const Query& q0 = from[order[static_cast<std::size_t>(s)].second];
    Vec3 mid = 0.5 * (q0.a + q0.b);
    const double L = (q0.b - q0.a).norm();
    Vec3 dir = L > 0.0 ? Vec3((q0.b - q0.a) / L) : Vec3::UnitX();
    std::uint32_t cost = order[static_cast<std::size_t>(s)].first;
    double step = 0.05;
    int rejected = 0;
    for (int it = 0; it < iterations && step > 1e-3; ++it) {
      const Vec3 m2 = mid + step * Vec3(g(rng), g(rng), g(rng));
      const Vec3 d2 = (dir + (L > 0.0 ? step / L : 0.0) * Vec3(g(rng), g(rng), g(rng))).normalized();
      const Vec3 a = m2 - 0.5 * L * d2, b = m2 + 0.5 * L * d2;
      if (!inside(a) || !inside(b)) continue;
      const std::uint32_t v = map.nearest(a, b, q0.radius).visited;
      if (v > cost) {
        cost = v;
        mid = m2;
        dir = d2;
        rejected = 0;
      } else if (++rejected >= 40) {
        step *= 0.5;
        rejected = 0;
      }
    }
    worst = std::max(worst, cost);
  }
  return worst;
}

// The load-time bound against the worst observed, per capsule and per tick.
struct BoundRow {
  std::size_t points = 0;
  std::vector<std::string> capsule;
  std::vector<std::size_t> bound;            // Controller::max_points_per_query per capsule query (its reach box)
  std::vector<std::uint32_t> random_max;     // worst points visited over the random poses (no hint)
  std::vector<std::uint32_t> replay_max;     // worst over the raster trajectory (with hints)
  std::vector<std::uint32_t> search_max;     // worst found by search_worst (no hint)
  std::vector<std::size_t> window_bound;     // the bound before the reach boxes: max_points_in_window(E) over the whole grid
  std::size_t tick_bound = 0;                // Controller::max_points_per_tick (Σ bound + 1 per query)
  std::uint32_t random_tick_max = 0, replay_tick_max = 0;
  std::size_t search_tick_sum = 0;           // Σ over the capsules of search_max (+1 each, as the bound)
  [[nodiscard]] double search_ratio() const {
    return search_tick_sum > 0 ? static_cast<double>(tick_bound) / static_cast<double>(search_tick_sum) : 0;
  }
  double ns_per_point = 0;                   // brute force: query time per point evaluated (p50)
  double floor_p50 = 0, floor_p999 = 0;      // the step with an empty map
  [[nodiscard]] double ratio() const { return random_tick_max > 0 ? static_cast<double>(tick_bound) / random_tick_max : 0; }
  // floor + every point of the bound at brute force's cost per point: the worst-case tick time the
  // bound implies (node visits are not in the bound; see README-field.md).
  [[nodiscard]] double implied_tick_us() const { return floor_p999 + static_cast<double>(tick_bound) * ns_per_point * 1e-3; }
};

struct StepOptions {
  bool quick = false;
  std::vector<std::size_t> sizes;  // empty: the default sizes (quick: the first two)
  bool progress = true;            // "generating and indexing..." on stderr
  int random_poses = 20'000;
};

struct Measurement {
  std::vector<Result> step, floor, queries;
  std::vector<BoundRow> bounds;
  double clock_overhead_us = 0;       // the step rows' clock (--cpu-time: the thread CPU clock)
  double wall_clock_overhead_us = 0;  // the query rows' clock (always the wall clock)
};

// The whole measurement: every size, every method. Returns an error message instead when a map
// cannot be loaded.
std::string measure(const StepOptions& o, Measurement& m) {
  std::vector<std::size_t> sizes = o.sizes;
  if (sizes.empty()) {
    sizes = {10'000, vf2::scene::kThesisCloudPoints, 1'000'000, 10'000'000};
    if (o.quick) sizes.resize(2);
  }
  g_cpu_clock_overhead_us = clock_overhead_us(&cpu_us);
  m.clock_overhead_us = g_cpu_time ? g_cpu_clock_overhead_us : clock_overhead_us(&wall_us);
  m.wall_clock_overhead_us = clock_overhead_us(&wall_us);
  const int fast_ticks = o.quick ? 2'000 : 20'000;
  const int poses = o.quick ? std::min(o.random_poses, 2'000) : o.random_poses;
  vf2::field::MapConfig mc;
  mc.bounds_min = Vec3(-3.0, -3.0, -1.0);
  mc.bounds_max = Vec3(3.0, 3.0, 2.5);
  vf2::ControllerConfig base;
  {  // the tick's floor: the same step with an empty map (the queries return at once)
    mc.max_points = 1;
    OccupancyMap empty(mc);
    (void)empty.load({});
    Result f = run_step("ours_empty_map", empty, base, fast_ticks, nullptr);
    f.kind = "floor";
    m.floor.push_back(f);
  }
  const auto random = random_poses(base, poses, 7);
  for (std::size_t n : sizes) {
    if (o.progress) std::fprintf(stderr, "vf2bench step: %zu points: generating and indexing...\n", n);
    const auto cloud = vf2::scene::default_bridge_cloud(n, 1);
    mc.max_points = n;
    auto map = std::make_unique<OccupancyMap>(mc);
    const auto rep = map->load(cloud);
    if (rep.status != vf2::Status::Ok) return rep.message;
    KdContext kd;
    kd.cloud = CloudAdaptor{map->points().data(), map->size()};
    kd.tree = std::make_unique<KdTree>(3, kd.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    kd.tree->buildIndex();
    if (o.progress) std::fprintf(stderr, "vf2bench step: %zu points: measuring...\n", n);

    const int brute_ticks = std::clamp(static_cast<int>(3e8 / static_cast<double>(n)), 20, fast_ticks);
    const int brute_run = o.quick ? std::min(brute_ticks, 500) : brute_ticks;
    {
      vf2::ControllerConfig c = base;
      c.nearest = vf2::NearestMethod::BruteForce;
      m.step.push_back(run_step("brute_force", *map, c, brute_run, nullptr));
    }
    {
      vf2::ControllerConfig c = base;
      c.nearest = vf2::NearestMethod::Thesis;
      m.step.push_back(run_step("thesis_voxel", *map, c, fast_ticks, nullptr));
    }
    {
      vf2::ControllerConfig c = base;
      c.nearest = vf2::NearestMethod::External;
      c.external = &kd_nearest;
      c.external_context = &kd;
      m.step.push_back(run_step("nanoflann_kdtree", *map, c, fast_ticks, nullptr));
    }
    std::vector<TickQueries> trajectory;
    m.step.push_back(run_step("ours", *map, base, fast_ticks, &trajectory));
    const std::size_t bound = m.step.back().bound;

    // The same queries without the rest of the step, side by side; and the random poses.
    std::vector<NearestResult> ours_replay, ours_random;
    const auto all = static_cast<std::size_t>(fast_ticks);
    m.queries.push_back(run_queries("replay", "ours", Method::Ours, *map, kd, trajectory, all, &ours_replay, nullptr));
    m.queries.back().bound = bound;
    m.queries.push_back(run_queries("replay", "nanoflann_kdtree", Method::Kd, *map, kd, trajectory, all, nullptr, &ours_replay));
    m.queries.push_back(run_queries("replay", "brute_force", Method::Brute, *map, kd, trajectory,
                                    static_cast<std::size_t>(brute_run), nullptr, &ours_replay));
    const Result& brute_replay = m.queries.back();
    const auto rp = static_cast<std::size_t>(poses);
    m.queries.push_back(run_queries("random", "ours", Method::OursNoHint, *map, kd, random, rp, &ours_random, nullptr));
    m.queries.back().bound = bound;
    m.queries.push_back(run_queries("random", "nanoflann_kdtree", Method::Kd, *map, kd, random, rp, nullptr, &ours_random));
    m.queries.push_back(run_queries("random", "brute_force", Method::Brute, *map, kd, random,
                                    std::min(rp, static_cast<std::size_t>(brute_run)), nullptr, &ours_random));

    BoundRow br;
    br.points = map->size();
    const vf2::Controller ctl(base);
    const int nq = random.empty() ? 0 : random.front().n;
    for (int j = 0; j < nq; ++j) {
      const int ci = random.front().q[static_cast<std::size_t>(j)].capsule;
      br.capsule.emplace_back(base.capsules.capsules[static_cast<std::size_t>(ci)].name.data());
      br.bound.push_back(ctl.max_points_per_query(*map, ci));
      br.window_bound.push_back(map->max_points_in_window(ctl.query_extent(ci)));
      std::vector<Query> mine;
      for (const TickQueries& t : random) mine.push_back(t.q[static_cast<std::size_t>(j)]);
      Vec3 rlo, rhi;
      ctl.reach_box(ci, rlo, rhi);
      br.search_max.push_back(search_worst(*map, mine, rlo, rhi, o.quick ? 2 : 8, o.quick ? 100 : 400,
                                           1000 + static_cast<std::uint64_t>(j)));
      br.search_tick_sum += br.search_max.back() + 1;
      std::uint32_t rmax = 0, tmax = 0;
      for (std::size_t k = 0; k < ours_random.size() / vf2::field::kMaxCapsules; ++k)
        rmax = std::max(rmax, ours_random[k * vf2::field::kMaxCapsules + static_cast<std::size_t>(j)].visited);
      for (std::size_t k = 0; k < ours_replay.size() / vf2::field::kMaxCapsules; ++k)
        tmax = std::max(tmax, ours_replay[k * vf2::field::kMaxCapsules + static_cast<std::size_t>(j)].visited);
      br.random_max.push_back(rmax);
      br.replay_max.push_back(tmax);
    }
    br.tick_bound = bound;
    for (const Result& q : m.queries)
      if (q.points == br.points && q.method == "ours")
        (q.kind == "random" ? br.random_tick_max : br.replay_tick_max) = q.max_visited;
    br.ns_per_point = brute_replay.p50_visited > 0 ? brute_replay.p50 * 1e3 / brute_replay.p50_visited : 0;
    br.floor_p50 = m.floor.front().p50;
    br.floor_p999 = m.floor.front().p999;
    m.bounds.push_back(br);
  }
  return {};
}

vf2bench::Json row_json(const Result& r) {
  vf2bench::Json j{{"method", r.method},
                   {"points", r.points},
                   {"ticks", r.ticks},
                   {"p50_us", r.p50},
                   {"p99_us", r.p99},
                   {"p999_us", r.p999},
                   {"max_us", r.max},
                   {"allocs", r.allocs},
                   {"max_visited", r.max_visited},
                   {"p50_visited", r.p50_visited},
                   {"p999_visited", r.p999_visited},
                   {"slow_visited", r.slow_visited},
                   {"max_nodes", r.max_nodes},
                   {"p50_nodes", r.p50_nodes},
                   {"p999_nodes", r.p999_nodes},
                   {"slow_nodes", r.slow_nodes}};
  if (r.method == "ours") j["visit_bound"] = r.bound;
  if (r.has_tail)
    j["tail"] = vf2bench::Json{{"wall_p50_us", r.wall_p50},
                               {"wall_p99_us", r.wall_p99},
                               {"wall_p999_us", r.wall_p999},
                               {"cpu_p50_us", r.cpu_p50},
                               {"cpu_p99_us", r.cpu_p99},
                               {"cpu_p999_us", r.cpu_p999},
                               {"switched_ticks", r.switched_ticks},
                               {"lost_ticks", r.lost_ticks},
                               {"quiet_p999_us", r.quiet_p999},
                               {"tail_ticks", r.tail_ticks},
                               {"tail_machine", r.tail_machine},
                               {"tail_more_work", r.tail_more_work},
                               {"tail_cpu_over_wall", r.tail_cpu_over_wall},
                               {"retime_p50_us", r.retime_p50},
                               {"tail_retime_p50_us", r.tail_retime_p50},
                               {"tail_retime_ordinary", r.tail_retime_ordinary},
                               {"retime_mismatches", r.retime_mismatches}};
  if (r.kind != "step") j["kind"] = r.kind;
  if (r.mismatches >= 0) j["mismatches_vs_ours"] = r.mismatches;
  if (r.kind == "replay" || r.kind == "random") {
    j["clock"] = r.clock;
    j["switched_out_ticks_left_out"] = r.preempted;
  }
  return j;
}

vf2bench::Json rows_json(const std::vector<Result>& results) {
  vf2bench::Json rows = vf2bench::Json::array();
  for (const Result& r : results) rows.push_back(row_json(r));
  return rows;
}

vf2bench::Json bounds_json(const std::vector<BoundRow>& bounds) {
  vf2bench::Json out = vf2bench::Json::array();
  for (const BoundRow& b : bounds) {
    vf2bench::Json caps = vf2bench::Json::array();
    for (std::size_t i = 0; i < b.capsule.size(); ++i)
      caps.push_back({{"capsule", b.capsule[i]},
                      {"bound", b.bound[i]},
                      {"window_bound_whole_grid", b.window_bound[i]},
                      {"search_max_visited", b.search_max[i]},
                      {"random_max_visited", b.random_max[i]},
                      {"replay_max_visited", b.replay_max[i]}});
    out.push_back({{"points", b.points},
                   {"tick_bound", b.tick_bound},
                   {"random_tick_max_visited", b.random_tick_max},
                   {"replay_tick_max_visited", b.replay_tick_max},
                   {"bound_over_random_worst", b.ratio()},
                   {"search_tick_sum_visited", b.search_tick_sum},
                   {"bound_over_search_worst", b.search_ratio()},
                   {"ns_per_point", b.ns_per_point},
                   {"implied_worst_tick_us", b.implied_tick_us()},
                   {"capsules", caps}});
  }
  return out;
}

const Result* find(const std::vector<Result>& results, const std::string& kind, const std::string& method,
                   std::size_t points) {
  for (const Result& r : results)
    if (r.kind == kind && r.method == method && r.points == points) return &r;
  return nullptr;
}

// The targets of issue #21 (core/README-field.md), for the sizes that were measured. Query-speed targets
// are on the replayed queries of the raster trajectory (the queries alone: the step's fixed part, the
// floor, is the same for every method and would hide the ratio).
std::vector<vf2bench::Target> targets(const Measurement& m) {
  std::vector<vf2bench::Target> t;
  const std::size_t thesis = vf2::scene::kThesisCloudPoints;
  if (const Result* s = find(m.step, "step", "ours", thesis)) {
    t.push_back({"whole tick, ours p99.9 at 92,841 points", s->p999, 20.0, "us", true});
    // Beside it, not instead of it: the same ticks less those the machine took (switched out, or wall time
    // lost off the CPU), which tells the machine's share of the tail from the algorithm's.
    if (s->has_tail)
      t.push_back({"whole tick, ours p99.9 at 92,841 points over the quiet ticks (not switched, no wall time lost)",
                   s->quiet_p999, 20.0, "us", true});
  }
  for (const BoundRow& b : m.bounds)
    if (b.points == thesis || b.points == 10'000'000)
    {
      t.push_back({vf2bench::format("visit bound / worst observed (random poses) at %zu points", b.points), b.ratio(),
                   2.0, "x", true});
      t.push_back({vf2bench::format("visit bound / worst found by the search (sum over capsules) at %zu points", b.points),
                   b.search_ratio(), 2.0, "x", true});
    }
  for (std::size_t n : {thesis, std::size_t{10'000'000}}) {
    const Result* ours = find(m.queries, "replay", "ours", n);
    if (ours == nullptr) continue;
    if (const Result* kd = find(m.queries, "replay", "nanoflann_kdtree", n)) {
      t.push_back({vf2bench::format("queries: nanoflann p50 / ours p50 at %zu points", n), kd->p50 / ours->p50, 3.0, "x", false});
      t.push_back({vf2bench::format("queries: nanoflann p99 / ours p99 at %zu points", n), kd->p99 / ours->p99, 3.0, "x", false});
    }
    if (const Result* br = find(m.queries, "replay", "brute_force", n))
      t.push_back({vf2bench::format("queries: brute force p50 / ours p50 at %zu points", n), br->p50 / ours->p50, 300.0, "x", false});
  }
  const Result* small = find(m.queries, "replay", "ours", thesis);
  const Result* big = find(m.queries, "replay", "ours", 10'000'000);
  if (small != nullptr && big != nullptr)
    t.push_back({"queries: ours p99 at 10 M / at 92,841", big->p99 / small->p99, 1.5, "x", true});
  return t;
}

std::string table_header() {
  return vf2bench::format("%-7s %-17s %10s %6s %5s %9s %9s %9s %9s %6s %9s %9s %9s %9s %9s %10s", "kind", "method",
                          "points", "ticks", "out", "p50_us", "p99_us", "p99.9_us", "max_us", "allocs", "vis_p50", "vis_max",
                          "vis_slow", "nodes_p50", "nodes_max", "bound");
}
std::string table_row(const Result& r) {
  return vf2bench::format("%-7s %-17s %10zu %6d %5ld %9.2f %9.2f %9.2f %9.2f %6ld %9.0f %9u %9.0f %9.0f %9u %10zu",
                          r.kind.c_str(), r.method.c_str(), r.points, r.ticks, r.preempted, r.p50, r.p99, r.p999, r.max, r.allocs, r.p50_visited,
                          r.max_visited, r.slow_visited, r.p50_nodes, r.max_nodes,
                          r.method == "ours" ? r.bound : std::size_t{0});
}
std::vector<std::string> summary_lines(const Measurement& m) {
  std::vector<std::string> s;
  s.push_back(vf2bench::format("clock overhead per reading: step/floor rows (%s) %.3f us (%s), replay/random rows "
                               "(wall) %.3f us, brute force there thread CPU (inside those times)",
                               g_cpu_time ? "thread CPU" : "wall", m.clock_overhead_us,
                               g_cpu_time ? "subtracted: the reading sits outside the wall readings, around the step"
                                          : "inside every time",
                               m.wall_clock_overhead_us));
  s.push_back(table_header());
  for (const auto* v : {&m.floor, &m.step, &m.queries})
    for (const Result& r : *v) s.push_back(table_row(r));
  for (const auto* v : {&m.floor, &m.step})
    for (const Result& r : *v)
      if (r.has_tail)
        s.push_back(vf2bench::format(
            "tail of %s %s %zu: p99.9 %.2f us (wall %.2f, cpu %.2f); %ld of %d ticks switched out, %ld lost > %.0f us "
            "wall; quiet ticks p99.9 %.2f us; the %ld ticks >= p99.9: %ld the machine's (switched or lost), %ld with "
            "more work than p99, cpu/wall median %.2f; re-timed: %ld below p99 (median %.2f us; all ticks %.2f us), "
            "%ld re-runs with other bits",
            r.kind.c_str(), r.method.c_str(), r.points, r.p999, r.wall_p999, r.cpu_p999, r.switched_ticks, r.ticks,
            r.lost_ticks, kLostUs, r.quiet_p999, r.tail_ticks, r.tail_machine, r.tail_more_work, r.tail_cpu_over_wall,
            r.tail_retime_ordinary, r.tail_retime_p50, r.retime_p50, r.retime_mismatches));
  for (const BoundRow& b : m.bounds) {
    std::string line = vf2bench::format(
        "bound at %zu points: %zu per tick vs worst observed %u (random poses) / %u (raster): %.1fx; "
        "search sum %zu (%.1fx); implied worst tick %.1f us (floor p99.9 %.2f us + %.2f ns/point); per capsule "
        "whole-grid window/bound/search/random/raster:",
        b.points, b.tick_bound, b.random_tick_max, b.replay_tick_max, b.ratio(), b.search_tick_sum, b.search_ratio(),
        b.implied_tick_us(), b.floor_p999, b.ns_per_point);
    for (std::size_t i = 0; i < b.capsule.size(); ++i)
      line += vf2bench::format(" %s %zu/%zu/%u/%u/%u", b.capsule[i].c_str(), b.window_bound[i], b.bound[i],
                               b.search_max[i], b.random_max[i], b.replay_max[i]);
    s.push_back(line);
  }
  for (const auto& target : targets(m)) s.push_back(target.describe());
  return s;
}

vf2bench::Json results_of(const Measurement& m) {
  vf2bench::Json r = vf2bench::Json::object();
  r["clock"] = g_cpu_time ? "thread_cpu" : "wall";
  r["clock_overhead_us"] = m.clock_overhead_us;
  r["clock_overhead_subtracted"] = g_cpu_time;  // step/floor rows: the CPU clock's own cost taken out (see run_step)
  r["query_clock"] = "wall";
  r["query_clock_overhead_us"] = m.wall_clock_overhead_us;
  r["rows"] = rows_json(m.step);
  r["floor"] = rows_json(m.floor);
  r["queries"] = rows_json(m.queries);
  r["bounds"] = bounds_json(m.bounds);
  return r;
}

int bench_step(int argc, char** argv) {
  CLI::App app{"Full Controller::step latency on the default bridge scene for brute force, the thesis's voxel "
               "index, a nanoflann kd-tree baseline and ours, at 10k / 92,841 / 1M / 10M points; the step's "
               "floor (empty map); the queries alone on the same trajectory and on random poses; the load-time "
               "visit bound against the worst observed.",
               "vf2bench step"};
  bool json = false;
  StepOptions o;
  std::string commit;
  app.add_flag("--json", json, "print one JSON document (machine, clock, results, targets) instead of the table");
  app.add_flag("--quick", o.quick, "10k and 92,841 points, fewer ticks and poses (for CI)");
  app.add_flag("--cpu-time", g_cpu_time,
               "time each tick with the thread's CPU clock (leaves out preemption by other processes)");
  app.add_option("--sizes", o.sizes, "only these point counts")
      ->delimiter(',')
      ->check(vf2::tools::whole_number<std::size_t>(1, 100'000'000))
      ->type_name("N,N,...");
  app.add_option("--poses", o.random_poses, "random poses per size (20,000)")
      ->check(vf2::tools::whole_number<int>(1, 10'000'000));
  app.add_option("--commit", commit, "the commit measured, recorded in the JSON document");
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;
  o.progress = !json;
  Measurement m;
  if (const std::string error = measure(o, m); !error.empty()) {
    std::fprintf(stderr, "vf2bench step: %s\n", error.c_str());
    return 1;
  }
  if (json) {
    vf2bench::Json doc{{"machine", vf2bench::machine_description()}};
    if (!commit.empty()) doc["commit"] = commit;
    doc["command"] = "vf2bench step --json" + std::string(g_cpu_time ? " --cpu-time" : "") + (o.quick ? " --quick" : "");
    doc["results"] = results_of(m);
    doc["targets"] = vf2bench::to_json(targets(m));
    doc["summary"] = summary_lines(m);
    std::printf("%s\n", vf2::tools::json_text(doc, -1).c_str());
  } else {
    std::printf("machine: %s\n", vf2bench::machine_description().c_str());
    for (const std::string& line : summary_lines(m)) std::printf("%s\n", line.c_str());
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
  Measurement m;
  if (const std::string error = measure(o, m); !error.empty()) throw std::runtime_error("step: " + error);
  vf2bench::Section s;
  s.results = results_of(m);
  s.targets = targets(m);
  if (suite.quick)
    s.quick_reduces = "10,000 and 92,841 points only (not 1 M, 10 M), 2,000 ticks per method instead of 20,000, "
                      "2,000 random poses instead of 20,000, brute force at most 500 ticks";
  s.summary = summary_lines(m);
  return s;
}

const vf2bench::Registrar registrar{"step", "full Controller::step latency: brute force, thesis voxels, kd-tree, ours",
                                    bench_step, collect, 20};

}  // namespace
