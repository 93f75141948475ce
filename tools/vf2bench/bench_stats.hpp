#pragma once
// What every vf2bench benchmark reports the same way: sample distributions (one percentile
// definition for all), targets with met/missed and by how much, and the section a benchmark hands to
// `vf2bench all` (its JSON results, its targets, its human summary lines).
#include <cstddef>
#include <string>
#include <vector>

#include "vf2/tools/json_out.hpp"

namespace vf2bench {

// Every report is an nlohmann::ordered_json document: keys in the order they are set (the report reads
// top-down as the run happened), non-finite numbers written as null. vf2::tools::json_text writes it.
using Json = vf2::tools::Json;

// Nearest-rank percentile with rounding: the sample at index round(p·(n−1)) of the sorted samples.
// (The same definition `step` has always used; p in [0, 1].)
[[nodiscard]] double percentile_of_sorted(const std::vector<double>& sorted, double p);
[[nodiscard]] double median(std::vector<double> samples);

struct Distribution {
  std::size_t n = 0;
  double mean = 0, min = 0, p50 = 0, p99 = 0, p999 = 0, max = 0;
};
[[nodiscard]] Distribution distribution(std::vector<double> samples);
// {"n", "mean_<unit>", "min_<unit>", "p50_<unit>", "p99_<unit>", "p999_<unit>", "max_<unit>"}
[[nodiscard]] Json to_json(const Distribution& d, const std::string& unit);

// A target of the issue: `value` against `limit`, met when value ≤ limit (at_most) or ≥ limit.
struct Target {
  std::string name;   // what is compared, e.g. "ours p99.9 at 92,841 points"
  double value = 0;
  double limit = 0;
  std::string unit;   // "us", "s", "x" (a ratio), ...
  bool at_most = true;
  [[nodiscard]] bool met() const { return at_most ? value <= limit : value >= limit; }
  // value / limit (how far from the limit, in both directions).
  [[nodiscard]] double ratio() const { return limit != 0 ? value / limit : 0.0; }
  [[nodiscard]] Json to_json() const;
  // "name: 94.7 us (limit <= 20 us): MISSED, 4.73x the limit"
  [[nodiscard]] std::string describe() const;
};
// [target.to_json(), ...]
[[nodiscard]] Json to_json(const std::vector<Target>& targets);

struct SuiteOptions {
  bool quick = false;  // CI size: what it reduces is stated by each benchmark (Section::quick_reduces)
};

struct Section {
  Json results = Json::object();
  std::vector<Target> targets;
  std::vector<std::string> summary;  // human lines, no trailing newline
  std::string quick_reduces;         // what --quick changed for this benchmark ("" when not quick)
};

// printf into a std::string.
[[nodiscard]] std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace vf2bench
