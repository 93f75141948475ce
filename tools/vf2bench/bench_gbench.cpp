// Google Benchmark runs collected for the JSON report — see bench_gbench.hpp.
#include "bench_gbench.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace vf2bench {
namespace {

// Keeps every per-repetition run (aggregates are recomputed here, so one median definition serves
// all of vf2bench), and forwards to the console reporter when asked.
class CollectingReporter final : public benchmark::BenchmarkReporter {
 public:
  explicit CollectingReporter(benchmark::BenchmarkReporter* forward) : forward_(forward) {}
  bool ReportContext(const Context& context) override {
    return forward_ == nullptr || forward_->ReportContext(context);
  }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration) continue;
      const std::string name = run.run_name.str();
      auto it = index_.find(name);
      if (it == index_.end()) {
        it = index_.emplace(name, results_.size()).first;
        results_.push_back(GbenchResult{});
        results_.back().name = name;
        results_.back().iterations = static_cast<long long>(run.iterations);
      }
      GbenchResult& r = results_[it->second];
      if (run.error_occurred) {
        r.error = run.error_message;
        continue;
      }
      // Adjusted times are per iteration in the run's time unit; GetTimeUnitMultiplier is per second.
      const double to_ns = 1e9 / benchmark::GetTimeUnitMultiplier(run.time_unit);
      r.cpu_ns.push_back(run.GetAdjustedCPUTime() * to_ns);
      r.real_ns.push_back(run.GetAdjustedRealTime() * to_ns);
    }
    if (forward_ != nullptr) forward_->ReportRuns(runs);
  }
  void Finalize() override {
    if (forward_ != nullptr) forward_->Finalize();
  }
  std::vector<GbenchResult> take() {
    for (GbenchResult& r : results_) {
      r.cpu_ns_median = median(r.cpu_ns);
      r.real_ns_median = median(r.real_ns);
    }
    return std::move(results_);
  }

 private:
  benchmark::BenchmarkReporter* forward_;
  std::map<std::string, std::size_t> index_;
  std::vector<GbenchResult> results_;
};

}  // namespace

std::vector<GbenchResult> run_gbench(const std::string& filter_regex, const GbenchOptions& options) {
  // Google Benchmark takes its run parameters only as command-line flags.
  std::string min_time = "--benchmark_min_time=" + format("%g", options.min_time_s);
  std::string reps = "--benchmark_repetitions=" + std::to_string(options.repetitions);
  std::string program = "vf2bench";
  std::vector<char*> args{program.data(), min_time.data(), reps.data()};
  int argc = static_cast<int>(args.size());
  benchmark::Initialize(&argc, args.data());
  benchmark::ConsoleReporter console;
  CollectingReporter collector(options.console ? &console : nullptr);
  benchmark::RunSpecifiedBenchmarks(&collector, filter_regex);
  return collector.take();
}

Json to_json(const std::vector<GbenchResult>& results) {
  Json list = Json::array();
  for (const GbenchResult& r : results) {
    Json j{{"name", r.name},
           {"iterations", r.iterations},
           {"repetitions", r.cpu_ns.size()},
           {"cpu_ns_median", r.cpu_ns_median},
           {"real_ns_median", r.real_ns_median},
           {"cpu_ns_per_repetition", r.cpu_ns}};
    if (!r.error.empty()) j["error"] = r.error;
    list.push_back(std::move(j));
  }
  return list;
}

}  // namespace vf2bench
