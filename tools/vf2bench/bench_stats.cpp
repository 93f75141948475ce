// Distributions, targets — see bench_stats.hpp.
#include "bench_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numeric>

namespace vf2bench {

double percentile_of_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const double last = static_cast<double>(sorted.size() - 1);
  const double rank = std::clamp(std::floor(p * last + 0.5), 0.0, last);
  return sorted[static_cast<std::size_t>(rank)];
}

double median(std::vector<double> samples) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  const std::size_t n = samples.size();
  return n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
}

Distribution distribution(std::vector<double> samples) {
  Distribution d;
  d.n = samples.size();
  if (samples.empty()) return d;
  std::sort(samples.begin(), samples.end());
  d.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(samples.size());
  d.min = samples.front();
  d.max = samples.back();
  d.p50 = percentile_of_sorted(samples, 0.50);
  d.p99 = percentile_of_sorted(samples, 0.99);
  d.p999 = percentile_of_sorted(samples, 0.999);
  return d;
}

Json to_json(const Distribution& d, const std::string& unit) {
  return Json{{"n", d.n},
              {"mean_" + unit, d.mean},
              {"min_" + unit, d.min},
              {"p50_" + unit, d.p50},
              {"p99_" + unit, d.p99},
              {"p999_" + unit, d.p999},
              {"max_" + unit, d.max}};
}

Json Target::to_json() const {
  return Json{{"name", name},           {"value", value}, {"limit", limit},
              {"unit", unit},           {"comparison", at_most ? "<=" : ">="},
              {"met", met()},           {"ratio_to_limit", ratio()}};
}

Json to_json(const std::vector<Target>& targets) {
  Json list = Json::array();
  for (const Target& t : targets) list.push_back(t.to_json());
  return list;
}

std::string Target::describe() const {
  std::string how;
  if (limit != 0) {
    if (at_most)
      how = met() ? format(" (%.1f %% below the limit)", (1.0 - ratio()) * 100.0)
                  : format(" by %.3gx (%.4g %s over)", ratio(), value - limit, unit.c_str());
    else
      how = met() ? format(" (%.3gx the minimum)", ratio())
                  : format(": %.3gx of the minimum (%.4g %s short)", ratio(), limit - value, unit.c_str());
  }
  return format("%s: %.4g %s (target %s %.4g %s): %s%s", name.c_str(), value, unit.c_str(), at_most ? "<=" : ">=",
                limit, unit.c_str(), met() ? "met" : "MISSED", how.c_str());
}

std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, fmt, args);
  va_end(args);
  return out;
}

}  // namespace vf2bench
