#include "vf2/rtos/perf_counter.hpp"

#include <cinttypes>
#include <cstdio>

namespace vf2::rtos {

std::string PerfCounter::format() const {
  const HistogramSummary s = summary();
  auto us = [](double ns) { return ns / 1000.0; };
  char buf[256];
  if (s.count == 0) {
    std::snprintf(buf, sizeof buf, "%s: 0 events", name_.c_str());
  } else {
    std::snprintf(buf, sizeof buf,
                  "%s: %" PRIu64 " events, mean %.1f us, min %.1f us, max %.1f us, p50 %.1f us, p99 %.1f us, "
                  "p99.9 %.1f us%s",
                  name_.c_str(), s.count, us(s.mean), us(static_cast<double>(s.min)), us(static_cast<double>(s.max)),
                  us(static_cast<double>(s.p50)), us(static_cast<double>(s.p99)), us(static_cast<double>(s.p999)),
                  s.overflow > 0 ? " (some beyond the histogram range)" : "");
  }
  return buf;
}

}  // namespace vf2::rtos
