// vf2bench coverage (issue 20): where the blast coverage is updated — in the real-time tick, or by a
// lower-priority thread from the telemetry ring — decided by measuring, side by side in one run (Google
// Benchmark, CPU ns per call, medians over repetitions):
//   BM_Coverage_ControllerStep   the full Controller::step on the 92,841-point bridge scene, the spot
//                                sweeping the web (the tick's main cost, as `vf2bench step`);
//   BM_Coverage_Step_q7_200      CoverageMap::step on the scene's blast points, the same sweep, q7 = 200 mm
//                                (the default stream; footprint radius 35 mm);
//   BM_Coverage_Step_q7_500      the same at the longest stream (500 mm, radius 88 mm: the most voxels);
//   BM_Coverage_Report           the off-line report (coverage %, over-blast, largest unblasted patch).
//   BM_Coverage_Step_q7_*_NoStatus  the same steps with the live view's status bytes switched off
//                                (CoverageMap::set_status_publishing(false)): the bytes' cost, side by side.
// Targets: the worst coverage step costs at most 5 % of the controller step (the ratio of the medians); the
// status bytes cost the coverage step at most 10 % (with / without, CPU medians, each stream length).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_gbench.hpp"
#include "bench_registry.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/coverage.hpp"
#include "vf2/core/field/occupancy_map.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/tools/cli_main.hpp"

namespace {

using vf2::Vec3;

struct Scene {
  std::vector<vf2::MapPoint> cloud, blast;
  Scene() {
    const vf2::scene::Scene sc = vf2::scene::default_bridge_scene();
    std::vector<vf2::field::MaterialClass> classes;
    cloud = sc.sample(vf2::scene::kThesisCloudPoints, 1, classes);
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (classes[i] == vf2::field::MaterialClass::Blast) blast.push_back(cloud[i]);
  }
};
const Scene& scene() {
  static const Scene s;
  return s;
}

// The spot sweeping the 600 × 300 mm raster area on the web (as vf2bench step's target), 2 mm in front.
Vec3 sweep(long tick) {
  const vf2::scene::BridgeLayout layout;
  const double t = static_cast<double>(tick) * 0.001;
  const double phase = std::fmod(t * 0.05, 1.0);
  return layout.raster_center + Vec3(-0.002, 0.3 * std::sin(2.0 * vf2::kPi * phase * 3.0), 0.15 * std::cos(2.0 * vf2::kPi * phase));
}

void coverage_step(benchmark::State& st, double q7, bool status = true) {
  vf2::CoverageMap m(vf2::CoverageConfig{});
  m.set_status_publishing(status);
  if (m.load(scene().blast).status != vf2::Status::Ok) {
    st.SkipWithError("the blast points were refused");
    return;
  }
  long tick = 0;
  std::uint64_t hit = 0;
  for (auto _ : st) {
    const vf2::CoverageTick t = m.step(sweep(tick++), Vec3::UnitX(), q7, true, 0.001);
    hit += t.voxels_hit;
    benchmark::DoNotOptimize(t);
  }
  st.counters["voxels_hit_per_step"] = static_cast<double>(hit) / static_cast<double>(std::max<long>(tick, 1));
  st.counters["voxels"] = static_cast<double>(m.size());
}
void BM_Coverage_Step_q7_200(benchmark::State& st) { coverage_step(st, 0.2); }
void BM_Coverage_Step_q7_500(benchmark::State& st) { coverage_step(st, 0.5); }
void BM_Coverage_Step_q7_200_NoStatus(benchmark::State& st) { coverage_step(st, 0.2, false); }
void BM_Coverage_Step_q7_500_NoStatus(benchmark::State& st) { coverage_step(st, 0.5, false); }
BENCHMARK(BM_Coverage_Step_q7_200);
BENCHMARK(BM_Coverage_Step_q7_200_NoStatus);
BENCHMARK(BM_Coverage_Step_q7_500);
BENCHMARK(BM_Coverage_Step_q7_500_NoStatus);

void BM_Coverage_ControllerStep(benchmark::State& st) {
  vf2::field::MapConfig mc;
  mc.max_points = scene().cloud.size() + 16;
  vf2::field::OccupancyMap map(mc);
  (void)map.load(scene().cloud);
  vf2::Controller c{vf2::ControllerConfig{}};
  vf2::StepInput in;
  in.dt = 0.001;
  in.targets.mode = vf2::TargetMode::PositionOrientation;
  in.targets.direction = Vec3::UnitX();
  long tick = 0;
  for (int k = 0; k < 200; ++k) {  // warm-up: reach the web
    in.targets.point = sweep(tick++);
    (void)c.step(in, &map);
  }
  for (auto _ : st) {
    in.targets.point = sweep(tick++);
    benchmark::DoNotOptimize(c.step(in, &map).status);
  }
}
BENCHMARK(BM_Coverage_ControllerStep);

void BM_Coverage_Report(benchmark::State& st) {
  vf2::CoverageMap m(vf2::CoverageConfig{});
  (void)m.load(scene().blast);
  for (long k = 0; k < 20'000; ++k) (void)m.step(sweep(k), Vec3::UnitX(), 0.2, true, 0.001);  // a partly blasted web
  for (auto _ : st) benchmark::DoNotOptimize(m.report().largest_unblasted);
}
BENCHMARK(BM_Coverage_Report)->Unit(benchmark::kMicrosecond);

constexpr const char* kFilter = "^BM_Coverage_";

vf2bench::Section measure(bool quick) {
  vf2bench::GbenchOptions g;
  g.min_time_s = quick ? 0.02 : 0.2;
  g.repetitions = quick ? 3 : 9;
  const auto runs = vf2bench::run_gbench(kFilter, g);
  vf2bench::Section s;
  s.results["google_benchmark"] = vf2bench::to_json(runs);
  if (quick) s.quick_reduces = "min time 0.02 s instead of 0.2 s per repetition, 3 repetitions instead of 9";
  double controller = 0, worst = 0;
  double with_status[2] = {0, 0}, without_status[2] = {0, 0};  // q7 = 200, 500 mm
  for (const auto& r : runs) {
    const bool no_status = r.name.find("_NoStatus") != std::string::npos;
    const int q = r.name.find("q7_500") != std::string::npos ? 1 : 0;
    if (r.name == "BM_Coverage_ControllerStep") controller = r.cpu_ns_median;
    if (r.name.rfind("BM_Coverage_Step_", 0) == 0) {
      if (no_status) without_status[q] = r.cpu_ns_median;
      else {
        with_status[q] = r.cpu_ns_median;
        worst = std::max(worst, r.cpu_ns_median);
      }
    }
    s.summary.push_back(vf2bench::format("%-28s %11.1f ns CPU (median of %zu)%s", r.name.c_str(), r.cpu_ns_median,
                                         r.cpu_ns.size(), r.error.empty() ? "" : (" ERROR " + r.error).c_str()));
  }
  const double ratio = controller > 0 ? worst / controller : std::nan("");
  s.results["coverage_step_to_controller_step"] = ratio;
  vf2bench::Target t;
  t.name = "worst coverage step / controller step (CPU medians, one run)";
  t.value = ratio;
  t.limit = 0.05;
  t.unit = "x";
  s.targets.push_back(t);
  s.summary.push_back(t.describe());
  const char* names[2] = {"200", "500"};
  for (int q = 0; q < 2; ++q) {
    const double r = without_status[q] > 0 ? with_status[q] / without_status[q] : std::nan("");
    s.results[std::string("status_bytes_ratio_q7_") + names[q]] = r;
    vf2bench::Target st;
    st.name = std::string("coverage step with / without the view's status bytes, q7 = ") + names[q] + " mm (CPU medians, one run)";
    st.value = r;
    st.limit = 1.10;
    st.unit = "x";
    s.targets.push_back(st);
    s.summary.push_back(st.describe());
  }
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{"The blast coverage's cost per tick beside the controller step (Google Benchmark).", "vf2bench coverage"};
  bool quick = false;
  std::string json;
  app.add_flag("--quick", quick, "min time 0.02 s per repetition, 3 repetitions");
  app.add_option("--json", json, "write the section as JSON to FILE ('-' = stdout)");
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;
  const vf2bench::Section s = measure(quick);
  for (const std::string& line : s.summary) std::printf("%s\n", line.c_str());
  if (!json.empty()) {
    vf2bench::Json doc{{"schema", "vf2bench-coverage/1"}, {"machine", vf2bench::machine_description()}, {"quick", quick},
                       {"results", s.results}, {"targets", vf2bench::to_json(s.targets)}};
    const std::string text = vf2::tools::json_text(doc);
    if (json == "-") std::printf("%s\n", text.c_str());
    else if (std::FILE* f = std::fopen(json.c_str(), "w")) {
      std::fputs(text.c_str(), f);
      std::fputs("\n", f);
      if (std::fclose(f) != 0) return 1;
    } else {
      std::fprintf(stderr, "vf2bench coverage: cannot write %s\n", json.c_str());
      return 1;
    }
  }
  return 0;
}

vf2bench::Section collect(const vf2bench::SuiteOptions& suite) { return measure(suite.quick); }

const vf2bench::Registrar coverage_registrar{"coverage", "the blast coverage's step beside the controller step (issue 20)",
                                             run, collect, 25};

}  // namespace
