// vf2bench kin: forward kinematics of the 13 frames + the Jacobians a tick needs, the baseline for
// the controller step. Google Benchmark; extra arguments are passed to it (e.g. --benchmark_format=json).
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_registry.hpp"
#include "vf2/core/kinematics.hpp"

namespace {

vf2::JointVec pose() {
  vf2::JointVec q;
  q << 0.3, -0.4, 0.5, 0.2, -0.6, 0.7, 0.25;
  return q;
}

void BM_ForwardKinematics13(benchmark::State& st) {
  const vf2::RobotModel m = vf2::thesis_vm6083_model();
  vf2::FrameSet fk;
  vf2::JointVec q = pose();
  for (auto _ : st) {
    q[0] += 1e-9;  // defeat hoisting
    benchmark::DoNotOptimize(vf2::forward_kinematics(m, q, fk));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematics13);

// FK + one Jacobian per frame (13): what the force mapping of a full tick costs at most.
void BM_FkPlus13Jacobians(benchmark::State& st) {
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
BENCHMARK(BM_FkPlus13Jacobians);

int run(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

const vf2bench::Registrar kin_registrar{"kin", "FK of 13 frames and 13 Jacobians (Google Benchmark options accepted)", run};

}  // namespace
