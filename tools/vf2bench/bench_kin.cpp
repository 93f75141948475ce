// vf2bench kin: forward kinematics of the 13 frames + the Jacobians a tick needs, the baseline for
// the controller step. Google Benchmark; extra arguments are passed to it (e.g. --benchmark_format=json).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench_gbench.hpp"
#include "bench_registry.hpp"
#include "vf2/core/kinematics.hpp"
#include "vf2/tools/cli_main.hpp"

namespace {

vf2::JointVec pose() {
  vf2::JointVec q;
  q << 0.3, -0.4, 0.5, 0.2, -0.6, 0.7, 0.25;
  return q;
}

void BM_Kin_ForwardKinematics13(benchmark::State& st) {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::FrameSet fk;
  vf2::JointVec q = pose();
  for (auto _ : st) {
    q[0] += 1e-9;  // defeat hoisting
    benchmark::DoNotOptimize(vf2::forward_kinematics(m, q, fk));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Kin_ForwardKinematics13);

// FK + one Jacobian per frame (13): what the force mapping of a full tick costs at most.
void BM_Kin_FkPlus13Jacobians(benchmark::State& st) {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::FrameSet fk;
  vf2::JointVec q = pose();
  for (auto _ : st) {
    q[0] += 1e-9;
    (void)vf2::forward_kinematics(m, q, fk);
    for (int link = 1; link <= 13; ++link) {
      vf2::Jacobian J = vf2::point_jacobian(m, fk, link, fk[link].p);
      benchmark::DoNotOptimize(J.data());
    }
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Kin_FkPlus13Jacobians);

constexpr const char* kKinFilter = "^BM_Kin_";

int run(int argc, char** argv) {
  CLI::App app{"Forward kinematics of the 13 frames and the 13 Jacobians of a tick (Google Benchmark).", "vf2bench kin"};
  app.allow_extras();  // everything else is Google Benchmark's
  app.footer("Other arguments go to Google Benchmark, e.g. --benchmark_format=json, --benchmark_repetitions=N,\n"
             "--benchmark_min_time=S, --benchmark_filter=REGEX (default: this family, ^BM_Kin_).");
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;
  // Google Benchmark parses its own flags from an argv: the program name, then what CLI11 left over.
  std::vector<std::string> rest = app.remaining();
  std::vector<char*> args{argv[0]};
  bool filtered = false;
  for (std::string& a : rest) {
    filtered = filtered || a.rfind("--benchmark_filter", 0) == 0;
    args.push_back(a.data());
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return vf2::tools::kExitUsage;
  // Only this family unless asked otherwise (every vf2bench family lives in the one registry).
  if (filtered) benchmark::RunSpecifiedBenchmarks();
  else benchmark::RunSpecifiedBenchmarks(kKinFilter);
  benchmark::Shutdown();
  return 0;
}

vf2bench::Section collect(const vf2bench::SuiteOptions& suite) {
  vf2bench::GbenchOptions g;
  g.min_time_s = suite.quick ? 0.02 : 0.2;
  g.repetitions = suite.quick ? 3 : 5;
  const auto runs = vf2bench::run_gbench(kKinFilter, g);
  vf2bench::Section s;
  s.results["google_benchmark"] = vf2bench::to_json(runs);
  if (suite.quick) s.quick_reduces = "min time 0.02 s instead of 0.2 s per repetition, 3 repetitions instead of 5";
  for (const auto& r : runs)
    s.summary.push_back(vf2bench::format("%-28s %9.1f ns CPU (median of %zu)%s", r.name.c_str(), r.cpu_ns_median,
                                         r.cpu_ns.size(), r.error.empty() ? "" : (" ERROR " + r.error).c_str()));
  return s;
}

const vf2bench::Registrar kin_registrar{"kin", "FK of 13 frames and 13 Jacobians (Google Benchmark options accepted)",
                                        run, collect, 10};

}  // namespace
