#pragma once
// Google Benchmark inside vf2bench: runs the registered benchmarks matching a regex and collects
// their per-repetition times (so `vf2bench all` can put medians into its JSON), optionally also
// printing Google Benchmark's own console table. Benchmark names carry their family as a prefix
// (BM_Kin_..., BM_Link_...) so each sub-command runs only its own.
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace vf2bench {

struct GbenchOptions {
  double min_time_s = 0.2;  // per repetition (Google Benchmark's --benchmark_min_time)
  int repetitions = 5;
  bool console = false;     // also print Google Benchmark's table on stdout
};

struct GbenchResult {
  std::string name;
  long long iterations = 0;           // of the first repetition
  std::vector<double> cpu_ns;         // per iteration, one value per repetition
  std::vector<double> real_ns;
  double cpu_ns_median = 0, real_ns_median = 0;
  std::string error;                  // SkipWithError message, "" when ok
};

std::vector<GbenchResult> run_gbench(const std::string& filter_regex, const GbenchOptions& options);
[[nodiscard]] Json to_json(const std::vector<GbenchResult>& results);

}  // namespace vf2bench
