// vf2bench loop: the 1 kHz periodic loop of vf2::rtos on this machine against cyclictest's floor.
//
//   vf2bench loop [--seconds N] [--json] [--priority P] [--cpu C] [--rounds R] [--phase US] [--no-cyclictest]
//
// Our side: a RealtimeRunner (SCHED_FIFO P, mlockall, prefaulted stack, /dev/cpu_dma_latency held at
// 0 like cyclictest does) running an empty task at 1 kHz for N seconds; the wake-up latency is
// wake − release on CLOCK_MONOTONIC into 1 µs buckets, "overruns" is the executor's counter (a tick
// finished after the next release).
// cyclictest side: `cyclictest -m -p P -i 1000 -D N -q -h 10000` (one thread, absolute
// clock_nanosleep on CLOCK_MONOTONIC — the same measurement), its histogram parsed into the same
// Histogram class so both sides get the same percentile definition. cyclictest has no overrun
// counter; ours is reported for it as the number of samples with latency ≥ the 1000 µs interval
// (a wake-up a whole period late: for an empty task that is exactly when ours counts an overrun).
//
// The two run one after the other, never concurrently: both are 1 kHz SCHED_FIFO threads at the same
// priority, and on a 2-core machine running them together would make each the other's main source of
// latency — the point is to compare our loop with the machine's floor, not with a loaded machine. To
// spread slow drifts of the background load evenly over both, --rounds R alternates them in R slices
// (ours, cyclictest, ours, …) of N/R seconds each and merges the histograms.
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/histogram.hpp"
#include "vf2/rtos/monotonic_clock.hpp"
#include "vf2/rtos/realtime.hpp"
#include "vf2/tools/cli_main.hpp"

namespace {

using vf2::hal::Nanoseconds;
using vf2::rtos::Histogram;

constexpr Nanoseconds kPeriod = 1'000'000;           // 1 kHz
constexpr Nanoseconds kBucket = 1'000;               // 1 µs, as cyclictest
constexpr std::size_t kBuckets = 10'000;             // 10 ms range (cyclictest -h 10000)
constexpr int kCyclictestIntervalUs = 1000;

struct Options {
  double seconds = 10.0;
  bool json = false;
  int priority = 80;
  int cpu = -1;
  int rounds = 1;
  bool cyclictest = true;
  long phase_us = -1;  // --phase: align our releases to whole ms + this offset (µs); default unaligned
};

// Fills `o` from the command line. Returns the exit code when the command should stop here (0 after
// --help, 2 after a usage error, CLI11 having printed the help or the error naming the option).
std::optional<int> parse(int argc, char** argv, Options& o) {
  CLI::App app{"Runs the vf2 1 kHz periodic loop for N seconds at SCHED_FIFO priority P, then cyclictest for N "
               "seconds at the same priority (the machine's floor), and reports wake-up latency "
               "p50/p99/p99.9/max, overruns and the ratio of the p99.9s.",
               "vf2bench loop"};
  int seconds = static_cast<int>(o.seconds);
  app.add_option("--seconds", seconds, "seconds for each side")->check(vf2::tools::whole_number(1, 86'400))->type_name("N")
      ->capture_default_str();
  app.add_flag("--json", o.json,
               "print {\"ours\": {...}, \"cyclictest\": {...} | null, \"ratio_p999\": x | null} instead of the summary");
  app.add_option("--priority", o.priority, "SCHED_FIFO priority of both (0 = SCHED_OTHER)")
      ->check(vf2::tools::whole_number(0, 99))->type_name("P")->capture_default_str();
  app.add_option("--cpu", o.cpu, "pin both to this CPU")->check(vf2::tools::whole_number(0, 4095))->type_name("C");
  app.add_option("--rounds", o.rounds, "alternate the two in R slices of N/R s each")
      ->check(vf2::tools::whole_number(1, 1000))->type_name("R")->capture_default_str();
  app.add_option("--phase", o.phase_us, "put our releases on whole milliseconds + US (default: unaligned, like cyclictest)")
      ->check(vf2::tools::whole_number(0L, 999L))->type_name("US");
  app.add_flag_callback("--no-cyclictest", [&o] { o.cyclictest = false; }, "measure our loop only");
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return code;
  o.seconds = seconds;
  if (o.seconds / o.rounds < 1.0) {
    std::fprintf(stderr, "vf2bench loop: --seconds / --rounds must be at least 1 s per slice (%d s / %d rounds)\n",
                 seconds, o.rounds);
    return vf2::tools::kExitUsage;
  }
  return std::nullopt;
}

class EmptyTask final : public vf2::rtos::Task {
 public:
  void tick(Nanoseconds) override {}
};

struct Side {
  bool ok = false;
  std::string error;         // why not, when !ok
  std::string sched;         // what it ran with
  Histogram latency{kBucket, kBuckets};
  std::uint64_t overruns = 0;
  std::uint64_t cycles = 0;
};

// One slice of our loop; its histogram is merged into `side`.
void run_ours(const Options& o, Nanoseconds duration, Side& side) {
  EmptyTask task;
  vf2::rtos::RealtimeRunnerConfig config;
  config.schedule.period = kPeriod;
  config.schedule.histogram_bucket = kBucket;
  config.schedule.histogram_buckets = kBuckets;
  config.thread.priority = o.priority;
  config.thread.cpu = o.cpu;
  config.thread.name = "vf2bench-loop";
  config.release_phase = o.phase_us < 0 ? -1 : o.phase_us * 1000;
  vf2::rtos::RealtimeRunner runner(task, config);
  const vf2::rtos::CpuDmaLatencyGuard dma_latency;
  runner.start();
  vf2::rtos::sleep_until(vf2::rtos::monotonic_now() + duration);
  runner.stop();
  const auto stats = runner.stats();  // exact after stop()
  side.sched = runner.report().describe() + (dma_latency.active() ? ", cpu_dma_latency 0" : "");
  side.overruns += stats.counters.overruns;
  side.cycles += stats.counters.cycles;
  side.latency.merge(runner.accounting()->wake_latency());
  side.ok = true;
}

std::string find_cyclictest() {
  const char* path = std::getenv("PATH");
  std::string dirs = std::string(path != nullptr ? path : "") + ":/usr/bin:/usr/sbin:/usr/local/bin";
  std::stringstream ss(dirs);
  for (std::string dir; std::getline(ss, dir, ':');) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/cyclictest";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

// One slice of cyclictest; parses its -h histogram and summary into `side`.
void run_cyclictest(const Options& o, const std::string& exe, int seconds, Side& side) {
  const std::string err_path = "/tmp/vf2bench-cyclictest-" + std::to_string(getpid()) + ".err";
  std::string cmd = exe + " -m -i " + std::to_string(kCyclictestIntervalUs) + " -D " + std::to_string(seconds) +
                    " -q -h " + std::to_string(kBuckets);
  // No -p for SCHED_OTHER: cyclictest 2.40 turns any -p (even -p 0) into SCHED_FIFO.
  cmd += o.priority > 0 ? " -p " + std::to_string(o.priority) : std::string(" --policy=other");
  if (o.cpu >= 0) cmd += " -a " + std::to_string(o.cpu);
  cmd += " 2>" + err_path;
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    side.error = "cannot start '" + cmd + "': " + std::strerror(errno);
    return;
  }
  Histogram slice(kBucket, kBuckets);
  long long min_us = -1, max_us = -1, overflows = 0;
  char line[256];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    unsigned long long bucket = 0, count = 0;
    if (line[0] != '#' && std::sscanf(line, "%llu %llu", &bucket, &count) == 2) {
      slice.add_to_bucket(static_cast<std::size_t>(bucket), count);
    } else {
      std::sscanf(line, "# Min Latencies: %lld", &min_us);
      std::sscanf(line, "# Max Latencies: %lld", &max_us);
      std::sscanf(line, "# Histogram Overflows: %lld", &overflows);
    }
  }
  const int status = pclose(pipe);
  std::string err_text;
  {
    std::ifstream err(err_path);
    std::stringstream buf;
    buf << err.rdbuf();
    err_text = buf.str();
    while (!err_text.empty() && (err_text.back() == '\n' || err_text.back() == ' ')) err_text.pop_back();
    for (char& c : err_text)
      if (c == '\n') c = ' ';  // one line in the report
    std::remove(err_path.c_str());
  }
  if (status != 0 || slice.count() + static_cast<std::uint64_t>(overflows) == 0) {
    side.error = "cyclictest failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                 ")" + (err_text.empty() ? std::string() : ": " + err_text);
    return;
  }
  if (overflows > 0) slice.add_to_bucket(kBuckets, static_cast<std::uint64_t>(overflows));
  if (min_us >= 0 && max_us >= 0) slice.set_extremes(min_us * 1000, max_us * 1000);
  // Samples a whole interval late (≥ 1000 µs) are what our executor calls overruns.
  std::uint64_t late = slice.overflow();
  for (std::size_t b = kCyclictestIntervalUs; b < kBuckets; ++b) late += slice.bucket(b);
  side.overruns += late;
  side.cycles += slice.count();
  side.latency.merge(slice);
  side.sched = o.priority > 0 ? "SCHED_FIFO " + std::to_string(o.priority) + ", mlockall" : "SCHED_OTHER";
  side.ok = true;
}

double us(Nanoseconds ns) { return static_cast<double>(ns) / 1000.0; }

// The --json form of one side: its latency summary, or null when it was not measured.
vf2bench::Json json_side(const Side& s) {
  if (!s.ok) return nullptr;
  const auto h = s.latency.summary();
  return vf2bench::Json{{"p50_us", us(h.p50)},
                        {"p99_us", us(h.p99)},
                        {"p999_us", us(h.p999)},
                        {"max_us", us(h.max)},
                        {"overruns", s.overruns}};
}

void print_side(const char* name, const Side& s) {
  if (!s.ok) {
    std::printf("  %-11s not measured: %s\n", name, s.error.c_str());
    return;
  }
  const auto h = s.latency.summary();
  std::printf("  %-11s p50 %8.1f us  p99 %8.1f us  p99.9 %8.1f us  max %8.1f us  overruns %" PRIu64
              "  (%" PRIu64 " samples, %" PRIu64 " beyond %zu us; %s)\n",
              name, us(h.p50), us(h.p99), us(h.p999), us(h.max), s.overruns, h.count, h.overflow,
              static_cast<std::size_t>(kBuckets), s.sched.c_str());
}

struct LoopMeasurement {
  int slice_s = 0;
  Side ours;
  Side ct;
  std::optional<double> ratio;  // p99.9 ours / cyclictest
};

// Fills `m` (Histogram is neither copyable nor movable: allocated once, at construction).
void measure(const Options& o, LoopMeasurement& m) {
  m.slice_s = static_cast<int>(o.seconds / o.rounds);
  const Nanoseconds slice_ns = static_cast<Nanoseconds>(m.slice_s) * vf2::hal::kNsPerSec;
  Side& ours = m.ours;
  Side& ct = m.ct;
  std::string ct_exe;
  if (o.cyclictest) {
    ct_exe = find_cyclictest();
    if (ct_exe.empty()) ct.error = "cyclictest not found (Debian: apt-get install rt-tests)";
  } else {
    ct.error = "skipped (--no-cyclictest)";
  }
  for (int round = 0; round < o.rounds; ++round) {
    run_ours(o, slice_ns, ours);
    if (!ct_exe.empty() && ct.error.empty()) {
      Side attempt;
      run_cyclictest(o, ct_exe, m.slice_s, attempt);
      if (!attempt.ok) {
        ct.ok = false;
        ct.error = attempt.error;
      } else {
        ct.latency.merge(attempt.latency);
        ct.overruns += attempt.overruns;
        ct.cycles += attempt.cycles;
        ct.sched = attempt.sched;
        ct.ok = true;
      }
    }
  }
  if (!ct.error.empty()) ct.ok = false;
  const auto ours_h = ours.latency.summary();
  const auto ct_h = ct.latency.summary();
  if (ct.ok && ct_h.p999 > 0) m.ratio = static_cast<double>(ours_h.p999) / static_cast<double>(ct_h.p999);
}

std::string ratio_line(const LoopMeasurement& m) {
  if (m.ratio)
    return vf2bench::format("ratio p99.9 ours/cyclictest: %.2f  (target <= 1.5: %s)", *m.ratio,
                            *m.ratio <= 1.5 ? "met" : "NOT met");
  return std::string("ratio p99.9: not available (") + (m.ct.ok ? "cyclictest p99.9 is 0" : "no cyclictest floor") +
         ")";
}

int run_loop_bench(int argc, char** argv) {
  Options o;
  if (auto code = parse(argc, argv, o)) return *code;
  if (!o.json)
    std::printf("vf2bench loop: 1 kHz for %d x %d s each, priority %d%s — %s\n", o.rounds,
                static_cast<int>(o.seconds / o.rounds), o.priority,
                o.cpu >= 0 ? (", cpu " + std::to_string(o.cpu)).c_str() : "", vf2bench::machine_description().c_str());
  LoopMeasurement m;
  measure(o, m);
  if (o.json) {
    const vf2bench::Json doc{{"ours", json_side(m.ours)},
                             {"cyclictest", json_side(m.ct)},
                             {"ratio_p999", m.ratio ? vf2bench::Json(*m.ratio) : vf2bench::Json()}};
    std::printf("%s\n", vf2::tools::json_text(doc, -1).c_str());
    if (!m.ct.ok) std::fprintf(stderr, "vf2bench loop: cyclictest not measured: %s\n", m.ct.error.c_str());
    return 0;
  }
  std::printf("wake-up latency (wake - release, CLOCK_MONOTONIC, 1 us buckets):\n");
  print_side("ours", m.ours);
  print_side("cyclictest", m.ct);
  std::printf("%s\n", ratio_line(m).c_str());
  if (m.ours.sched.rfind("SCHED_FIFO", 0) != 0)
    std::printf("note: our loop did not get SCHED_FIFO; the numbers above are not real-time numbers.\n");
  return 0;
}

// The `vf2bench all` form of one side: always an object, with the reason when it was not measured.
vf2bench::Json side_json(const Side& s) {
  if (!s.ok) return vf2bench::Json{{"measured", false}, {"error", s.error}};
  const auto h = s.latency.summary();
  return vf2bench::Json{{"measured", true},         {"sched", s.sched},     {"samples", h.count},
                        {"p50_us", us(h.p50)},      {"p99_us", us(h.p99)},  {"p999_us", us(h.p999)},
                        {"max_us", us(h.max)},      {"overruns", s.overruns}, {"beyond_histogram", h.overflow}};
}

std::string side_line(const char* name, const Side& s) {
  if (!s.ok) return vf2bench::format("%-11s not measured: %s", name, s.error.c_str());
  const auto h = s.latency.summary();
  return vf2bench::format("%-11s p50 %7.1f us  p99 %7.1f us  p99.9 %7.1f us  max %8.1f us  overruns %" PRIu64
                          " of %" PRIu64 "  (%s)",
                          name, us(h.p50), us(h.p99), us(h.p999), us(h.max), s.overruns, h.count, s.sched.c_str());
}

// `vf2bench all`: the default priority (SCHED_FIFO 80), two alternating rounds.
vf2bench::Section collect(const vf2bench::SuiteOptions& suite) {
  Options o;
  o.seconds = suite.quick ? 2.0 : 10.0;
  o.rounds = 2;
  LoopMeasurement m;
  measure(o, m);
  // The runner locked all memory, present and future (mlockall MCL_FUTURE), as a real-time process
  // must; the benchmarks after this one in the same process measure ordinary memory again.
  (void)munlockall();
  vf2bench::Section s;
  s.results = vf2bench::Json{{"period_us", static_cast<double>(kPeriod) / 1000.0},
                             {"seconds_each", o.seconds},
                             {"rounds", o.rounds},
                             {"priority", o.priority},
                             {"ours", side_json(m.ours)},
                             {"cyclictest", side_json(m.ct)},
                             {"ratio_p999", m.ratio ? vf2bench::Json(*m.ratio) : vf2bench::Json()}};
  if (m.ratio) s.targets.push_back({"loop p99.9 ours / cyclictest", *m.ratio, 1.5, "x", true});
  if (suite.quick) s.quick_reduces = "2 s for each side (2 rounds of 1 s) instead of 10 s (2 rounds of 5 s)";
  s.summary.push_back(side_line("ours", m.ours));
  s.summary.push_back(side_line("cyclictest", m.ct));
  s.summary.push_back(ratio_line(m));
  if (m.ours.sched.rfind("SCHED_FIFO", 0) != 0)
    s.summary.push_back("note: our loop did not get SCHED_FIFO; these are not real-time numbers");
  return s;
}

const vf2bench::Registrar kLoopRegistrar{
    "loop", "1 kHz periodic loop wake-up latency vs cyclictest (--seconds N --json --priority P)", run_loop_bench,
    collect, 30};

}  // namespace
