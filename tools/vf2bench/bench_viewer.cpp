// vf2bench viewer: does the operator's view cost the control tick anything?
//
//   vf2bench viewer [--rounds R] [--slice-seconds S] [--clients K] [--rt-cpu C] [--viewer-cpu C]
//                   [--burn-us U] [--stall-seconds S] [--stall-queue-kib Q] [--samples FILE] [--json FILE]
//
// The sim board's whole tick (scenario script, mocks, ControlApp with the ViewPublisher's snapshot) runs
// on a RealtimeRunner at 1 kHz of wall time (SCHED_FIFO P when granted), pinned to --rt-cpu; the viewer
// server (tools/viewer) runs beside it on its own thread pinned to --viewer-cpu, with the K clients — the
// layout of the bridge PC, where the control thread has a core of its own and the viewer runs on another.
//
// The machine this runs on is shared, and its load changes within seconds, so one long phase of each
// condition measures the load as much as the viewer. Instead R PAIRS of short slices, 0 clients then K
// clients, each S s: slow drifts fall on both halves of a pair, and the comparison is the MEDIAN over the
// pairs of (with / without) for p50, p99 and p99.9 — plus the pooled distributions. Measured per tick, in
// the task: the wall time of the tick (CLOCK_MONOTONIC around it) and the control thread's own CPU time
// (CLOCK_THREAD_CPUTIME_ID around it: what the tick itself consumed, without the time it was preempted);
// and the runner's overruns. Instruction counts per tick come from callgrind (tools/vf2bench/
// viewer_instructions.sh runs this benchmark under valgrind: the tick of each condition is its own
// noinline function, tick_without_clients / tick_with_clients).
//
// Negative control: --burn-us U adds U µs of busy work to every tick WITH clients only — a viewer that
// cost the tick U µs. The paired ratio must then exceed the target (the measurement can see a cost).
//
// Then S s of a client that subscribes to everything and never reads, replaced by a new one whenever the
// server drops it (so a stalled client is connected all the time): the process's resident memory sampled
// every second (--samples FILE: CSV) must stay flat. --stall-queue-kib sets the server's per-client queue
// (negative control: a very large queue grows the memory).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/histogram.hpp"
#include "vf2/rtos/monotonic_clock.hpp"
#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/tools/cli_main.hpp"
#include "vf2/viewer/view_server.hpp"

namespace {

using vf2::hal::Nanoseconds;
using vf2bench::Json;
constexpr Nanoseconds kMs = vf2::hal::kNsPerMs;

// A WebSocket client of the Foxglove protocol: handshake, subscribe to channels 1..7, then read (or not).
class Client {
 public:
  Client(std::uint16_t port, bool reads, int cpu) : reads_(reads) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (!reads) {
      const int small = 4096;
      (void)setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    const std::string hs = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                           "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                           "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
    ok_ = ok_ && ::send(fd_, hs.data(), hs.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(hs.size());
    std::string subscribe = R"({"op":"subscribe","subscriptions":[)";
    for (int i = 1; i <= 7; ++i) subscribe += (i > 1 ? "," : "") + std::string(R"({"id":)") + std::to_string(i) + R"(,"channelId":)" + std::to_string(i) + "}";
    subscribe += "]}";
    std::string frame{static_cast<char>(0x81), static_cast<char>(0x80 | 126), static_cast<char>(subscribe.size() >> 8),
                      static_cast<char>(subscribe.size() & 0xFF), 0, 0, 0, 0};  // mask 0: payload unchanged
    frame += subscribe;
    ok_ = ok_ && ::send(fd_, frame.data(), frame.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(frame.size());
    if (reads_) reader_ = std::thread([this, cpu] {
      std::string pin_error;
      (void)vf2::viewer::pin_current_thread(cpu, pin_error);  // the clients stand where the viewer does
      char buf[65536];
      while (!stop_.load(std::memory_order_relaxed)) {
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n <= 0) break;
        bytes_.fetch_add(static_cast<std::uint64_t>(n), std::memory_order_relaxed);
      }
    });
  }
  ~Client() {
    stop_.store(true);
    ::shutdown(fd_, SHUT_RDWR);
    if (reader_.joinable()) reader_.join();
    ::close(fd_);
  }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::uint64_t bytes() const { return bytes_.load(); }

 private:
  int fd_ = -1;
  bool reads_;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> bytes_{0};
  std::thread reader_;
};

Nanoseconds clock_ns(clockid_t id) {
  timespec t{};
  (void)clock_gettime(id, &t);
  return static_cast<Nanoseconds>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// Per slice, written by the control thread only (single writer), read after the runner stopped.
struct SliceHistograms {
  vf2::rtos::Histogram wall{100, 200'000};  // 0.1 µs buckets, 20 ms range
  vf2::rtos::Histogram cpu{100, 200'000};
};

// The two conditions' ticks are two functions, so that callgrind counts each one's instructions apart (and
// a third for the settling second, counted in neither).
// noipa, not just noinline: GCC would otherwise fold the identical bodies into one symbol (IPA-ICF) and
// callgrind would find no tick_without_clients; the empty asm keeps the call from becoming a tail jump.
__attribute__((noipa)) void tick_settling(vf2::hil::SimWorld& world) {
  world.step_once();
  asm volatile("" ::: "memory");
}
__attribute__((noipa)) void tick_without_clients(vf2::hil::SimWorld& world) {
  world.step_once();
  asm volatile("" ::: "memory");
}
__attribute__((noipa)) void tick_with_clients(vf2::hil::SimWorld& world, Nanoseconds burn_ns) {
  world.step_once();
  if (burn_ns > 0) {  // the negative control: a viewer that cost the tick burn_ns of CPU
    const Nanoseconds until = clock_ns(CLOCK_THREAD_CPUTIME_ID) + burn_ns;
    while (clock_ns(CLOCK_THREAD_CPUTIME_ID) < until) {
    }
  }
}

// The sim board's tick on the real-time thread: the world's lockstep step (its ManualClock advances one
// period per call), the same work as vf2d's tick, timed around it.
struct WorldTask final : vf2::rtos::Task {
  vf2::hil::SimWorld* world = nullptr;
  SliceHistograms* into = nullptr;
  bool with_clients = false;
  bool settling = false;
  Nanoseconds burn_ns = 0;
  void tick(Nanoseconds) override {
    const Nanoseconds w0 = clock_ns(CLOCK_MONOTONIC), c0 = clock_ns(CLOCK_THREAD_CPUTIME_ID);
    if (settling)
      tick_settling(*world);
    else if (with_clients)
      tick_with_clients(*world, burn_ns);
    else
      tick_without_clients(*world);
    const Nanoseconds c1 = clock_ns(CLOCK_THREAD_CPUTIME_ID), w1 = clock_ns(CLOCK_MONOTONIC);
    if (into != nullptr) {
      into->wall.record(w1 - w0);
      into->cpu.record(c1 - c0);
    }
  }
};

struct SliceResult {
  double wall_p50, wall_p99, wall_p999, cpu_p50, cpu_p99, cpu_p999;
  std::uint64_t overruns, ticks;
};

struct Condition {
  SliceHistograms pooled;
  std::vector<SliceResult> slices;
  std::uint64_t overruns = 0, ticks = 0;
};

double us(Nanoseconds v) { return static_cast<double>(v) * 1e-3; }

Json pooled_json(const Condition& c) {
  const auto w = c.pooled.wall.summary(), p = c.pooled.cpu.summary();
  Json j;
  j["ticks"] = c.ticks;
  j["overruns"] = c.overruns;
  j["wall_us"] = {{"p50", us(w.p50)}, {"p99", us(w.p99)}, {"p999", us(w.p999)}, {"max", us(w.max)}};
  j["cpu_us"] = {{"p50", us(p.p50)}, {"p99", us(p.p99)}, {"p999", us(p.p999)}, {"max", us(p.max)}};
  return j;
}

double rss_mib() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

int run_viewer_bench(int argc, char** argv) {
  double slice_seconds = 2, stall_seconds = 30;
  int rounds = 20, clients = 4, priority = 80;
  const long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  int rt_cpu = ncpu >= 2 ? 1 : -1, viewer_cpu = ncpu >= 2 ? 0 : -1;
  double burn_us = 0;
  std::size_t stall_queue_kib = 8u << 10;
  std::string json_path, samples_path;
  CLI::App app{"The control tick with 0 and K viewer clients in alternating pairs, and memory with a client that never reads"};
  app.add_option("--rounds", rounds, "pairs of slices (0 clients, then K clients); 0 = only the stalled client")->check(CLI::Range(0, 1000));
  app.add_option("--slice-seconds", slice_seconds, "seconds of each slice")->check(CLI::Range(0.5, 600.0));
  app.add_option("--clients", clients, "clients in the second slice of each pair")->check(CLI::Range(1, 16));
  app.add_option("--priority", priority, "SCHED_FIFO priority of the tick (0 = SCHED_OTHER)")->check(CLI::Range(0, 99));
  app.add_option("--rt-cpu", rt_cpu, "pin the control thread to this CPU (-1 = none; default 1 on 2+ CPUs)")->check(CLI::Range(-1, 1023));
  app.add_option("--viewer-cpu", viewer_cpu, "pin the server and the clients to this CPU (-1 = none; default 0 on 2+ CPUs)")->check(CLI::Range(-1, 1023));
  app.add_option("--burn-us", burn_us, "negative control: busy work added to every tick with clients (us)")->check(CLI::Range(0.0, 500.0));
  app.add_option("--stall-seconds", stall_seconds, "seconds with a client that never reads (0 = none)")->check(CLI::Range(0.0, 7200.0));
  app.add_option("--stall-queue-kib", stall_queue_kib, "the server's per-client queue (KiB); default 8192, as vf2d")
      ->check(CLI::Range(std::size_t{64}, std::size_t{4} << 20));
  app.add_option("--samples", samples_path, "CSV of the stalled client's memory samples (t_s, rss_mib, ...)");
  app.add_option("--json", json_path, "write the results as one JSON document to this file ('-' = stdout)");
  if (const auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;

  vf2::runtime::ViewPublisher view;
  vf2::hil::ScenarioOptions opt;
  opt.out_dir = "/tmp/vf2bench-viewer-" + std::to_string(getpid());
  opt.live_status = false;
  opt.view = &view;
  vf2::hil::SimWorld world(opt, vf2::scene::default_bridge_cloud(vf2::scene::kThesisCloudPoints, 1));
  // The operator arms and holds the dead-man; the controller steps with the map every tick (Ready → Teleop).
  world.script = [&world](Nanoseconds now) {
    if (now == 800 * kMs) world.app->request(vf2::runtime::Request::Reset);
    if (now == 1200 * kMs) world.app->request(vf2::runtime::Request::Teleop);
    world.board->falcon_mock().set_buttons(now >= 1000 * kMs ? 0x1 : 0x0);
  };
  world.telemetry->start_writer();
  vf2::viewer::ViewServerConfig sc;
  sc.cpu = viewer_cpu;
  sc.max_queue_bytes = stall_queue_kib << 10;
  vf2::viewer::ViewServer server(view, sc);
  std::string error;
  if (!server.start(error)) {
    std::fprintf(stderr, "vf2bench viewer: %s\n", error.c_str());
    return 1;
  }
  WorldTask task;
  task.world = &world;
  task.burn_ns = static_cast<Nanoseconds>(burn_us * 1e3);
  std::string sched;
  auto run_slice = [&](Condition& c, bool with, double s) {
    SliceHistograms h;
    task.into = &h;
    task.with_clients = with;
    vf2::rtos::RealtimeRunnerConfig rc;
    rc.schedule.period = kMs;
    rc.thread.priority = priority;
    rc.thread.cpu = rt_cpu;
    rc.thread.name = "vf2bench-view";
    vf2::rtos::RealtimeRunner runner(task, rc);
    runner.start();
    vf2::rtos::sleep_until(vf2::rtos::monotonic_now() + static_cast<Nanoseconds>(s * 1e9));
    runner.stop();
    task.into = nullptr;
    const auto st = runner.stats();
    sched = runner.report().describe();
    const auto w = h.wall.summary(), p = h.cpu.summary();
    c.slices.push_back({us(w.p50), us(w.p99), us(w.p999), us(p.p50), us(p.p99), us(p.p999), st.counters.overruns, st.counters.cycles});
    c.overruns += st.counters.overruns;
    c.ticks += st.counters.cycles;
    c.pooled.wall.merge(h.wall);
    c.pooled.cpu.merge(h.cpu);
  };
  // Settle: the first second runs the arming script (Ready → Teleop) in neither condition.
  {
    Condition settle;
    task.settling = true;
    run_slice(settle, false, 1.5);
    task.settling = false;
  }
  Condition none, some;
  std::uint64_t client_bytes = 0;
  int clients_failed = 0;
  for (int r = 0; r < rounds; ++r) {
    run_slice(none, false, slice_seconds);
    std::vector<std::unique_ptr<Client>> cs;
    for (int i = 0; i < clients; ++i) cs.push_back(std::make_unique<Client>(server.port(), true, viewer_cpu));
    for (const auto& c : cs) clients_failed += c->ok() ? 0 : 1;
    vf2::rtos::sleep_until(vf2::rtos::monotonic_now() + 200 * kMs);  // subscribed, the map sent
    run_slice(some, true, slice_seconds);
    for (const auto& c : cs) client_bytes += c->bytes();
  }

  // A client that never reads, replaced when the server drops it.
  struct Sample {
    double t_s, rss_mib;
    std::uint64_t queued_bytes, clients_connected, clients_dropped, frames_dropped;
  };
  std::vector<Sample> samples;
  std::uint64_t stalled_clients = 0;
  if (stall_seconds > 0) {
    std::unique_ptr<Client> stalled = std::make_unique<Client>(server.port(), false, viewer_cpu);
    ++stalled_clients;
    vf2::rtos::RealtimeRunnerConfig rc;
    rc.schedule.period = kMs;
    rc.thread.priority = priority;
    rc.thread.cpu = rt_cpu;
    task.settling = true;  // neither condition's
    task.burn_ns = 0;
    vf2::rtos::RealtimeRunner runner(task, rc);
    runner.start();
    const Nanoseconds t0 = vf2::rtos::monotonic_now();
    for (int s = 1; s <= static_cast<int>(stall_seconds); ++s) {
      vf2::rtos::sleep_until(t0 + s * 1'000 * kMs);
      const auto st = server.stats();
      samples.push_back({static_cast<double>(s), rss_mib(), st.queued_bytes, st.clients_connected, st.clients_dropped, st.frames_dropped});
      if (st.clients_connected == 0) {  // dropped by the server: the next stalled client
        stalled = std::make_unique<Client>(server.port(), false, viewer_cpu);
        ++stalled_clients;
      }
    }
    runner.stop();
  }
  const auto ss = server.stats();
  server.stop();
  (void)world.telemetry->finish();

  // The paired comparison: per pair (with / without), the median over the pairs.
  auto paired = [&](double SliceResult::*field) -> Json {
    std::vector<double> ratios;
    int higher = 0;
    for (std::size_t i = 0; i < none.slices.size() && i < some.slices.size(); ++i) {
      const double a = none.slices[i].*field, b = some.slices[i].*field;
      if (a <= 0) continue;
      ratios.push_back(b / a);
      higher += b > a ? 1 : 0;
    }
    if (ratios.empty()) return nullptr;  // nothing measured
    const auto d = vf2bench::distribution(ratios);
    return {{"median_ratio", d.p50}, {"min_ratio", d.min}, {"max_ratio", d.max}, {"pairs", ratios.size()}, {"pairs_with_clients_higher", higher}};
  };
  Json doc;
  doc["schema"] = "vf2bench-viewer/2";
  doc["machine"] = vf2bench::machine_description();
  doc["sched"] = sched;
  doc["rt_cpu"] = rt_cpu;
  doc["viewer_cpu"] = viewer_cpu;
  doc["rounds"] = rounds;
  doc["slice_seconds"] = slice_seconds;
  doc["clients"] = clients;
  doc["clients_failed_to_connect"] = clients_failed;
  doc["burn_us"] = burn_us;
  doc["target_ratio"] = 1.1;
  if (rounds > 0) {
    doc["no_clients"] = pooled_json(none);
    doc["with_clients"] = pooled_json(some);
    doc["with_clients"]["bytes_read"] = client_bytes;
    const auto a = none.pooled.wall.summary(), b = some.pooled.wall.summary();
    const auto ac = none.pooled.cpu.summary(), bc = some.pooled.cpu.summary();
    doc["pooled_ratio"] = {{"wall_p999", a.p999 > 0 ? Json(static_cast<double>(b.p999) / static_cast<double>(a.p999)) : Json(nullptr)},
                           {"cpu_p999", ac.p999 > 0 ? Json(static_cast<double>(bc.p999) / static_cast<double>(ac.p999)) : Json(nullptr)}};
    doc["paired"] = {{"wall_p50", paired(&SliceResult::wall_p50)}, {"wall_p99", paired(&SliceResult::wall_p99)},
                     {"wall_p999", paired(&SliceResult::wall_p999)}, {"cpu_p50", paired(&SliceResult::cpu_p50)},
                     {"cpu_p99", paired(&SliceResult::cpu_p99)}, {"cpu_p999", paired(&SliceResult::cpu_p999)}};
  } else {
    doc["no_clients"] = nullptr;
    doc["with_clients"] = nullptr;
  }
  if (samples.empty()) {
    doc["stalled_client"] = nullptr;
  } else {
    // Flat: the growth after the first minute (the map, the queues and the allocator's arenas are set up
    // by then) — the last sample against the one at 60 s (or the first, in shorter runs).
    const Sample& ref = samples[std::min<std::size_t>(samples.size() - 1, 59)];
    double rss_max = 0;
    std::uint64_t queued_max = 0;
    for (const Sample& s : samples) {
      rss_max = std::max(rss_max, s.rss_mib);
      queued_max = std::max(queued_max, s.queued_bytes);
    }
    doc["stalled_client"] = {{"seconds", samples.size()}, {"queue_kib", stall_queue_kib}, {"rss_first_mib", samples.front().rss_mib},
                             {"rss_at_ref_mib", ref.rss_mib}, {"ref_s", ref.t_s}, {"rss_last_mib", samples.back().rss_mib},
                             {"rss_max_mib", rss_max}, {"growth_after_ref_mib", samples.back().rss_mib - ref.rss_mib},
                             {"max_queued_bytes", queued_max}, {"stalled_clients_connected", stalled_clients},
                             {"clients_dropped", ss.clients_dropped}, {"frames_dropped", ss.frames_dropped}};
    if (!samples_path.empty()) {
      std::FILE* f = std::fopen(samples_path.c_str(), "w");
      if (f == nullptr) {
        std::fprintf(stderr, "vf2bench viewer: cannot write %s\n", samples_path.c_str());
        return 1;
      }
      std::fprintf(f, "t_s,rss_mib,queued_bytes,clients_connected,clients_dropped,frames_dropped\n");
      for (const Sample& s : samples)
        std::fprintf(f, "%.0f,%.2f,%llu,%llu,%llu,%llu\n", s.t_s, s.rss_mib, static_cast<unsigned long long>(s.queued_bytes),
                     static_cast<unsigned long long>(s.clients_connected), static_cast<unsigned long long>(s.clients_dropped),
                     static_cast<unsigned long long>(s.frames_dropped));
      std::fclose(f);
    }
  }
  const std::string text = vf2::tools::json_text(doc);
  if (json_path == "-") {
    std::printf("%s\n", text.c_str());
  } else {
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      out << text << "\n";
      if (!out) {
        std::fprintf(stderr, "vf2bench viewer: cannot write %s\n", json_path.c_str());
        return 1;
      }
    }
    std::printf("tick (%s; control thread cpu %d, viewer cpu %d), %d pairs of %g s slices, %d clients%s:\n", sched.c_str(), rt_cpu,
                viewer_cpu, rounds, slice_seconds, clients, burn_us > 0 ? vf2bench::format(" [NEGATIVE CONTROL: +%g us per tick with clients]", burn_us).c_str() : "");
    if (rounds > 0) {
      for (const char* cond : {"no_clients", "with_clients"}) {
        const Json& c = doc[cond];
        std::printf("  %-12s wall p50 %.1f p99 %.1f p99.9 %.1f max %.1f us | cpu p50 %.1f p99 %.1f p99.9 %.1f us | overruns %llu of %llu\n", cond,
                    c["wall_us"]["p50"].get<double>(), c["wall_us"]["p99"].get<double>(), c["wall_us"]["p999"].get<double>(),
                    c["wall_us"]["max"].get<double>(), c["cpu_us"]["p50"].get<double>(), c["cpu_us"]["p99"].get<double>(),
                    c["cpu_us"]["p999"].get<double>(), c["overruns"].get<unsigned long long>(), c["ticks"].get<unsigned long long>());
      }
      for (const char* k : {"wall_p50", "wall_p99", "wall_p999", "cpu_p50", "cpu_p99", "cpu_p999"}) {
        const Json& p = doc["paired"][k];
        if (p.is_null()) {
          std::printf("  paired %-9s not measured\n", k);
          continue;
        }
        std::printf("  paired %-9s median ratio %.3f (min %.3f, max %.3f; with clients higher in %d of %zu pairs)\n", k,
                    p["median_ratio"].get<double>(), p["min_ratio"].get<double>(), p["max_ratio"].get<double>(),
                    p["pairs_with_clients_higher"].get<int>(), p["pairs"].get<std::size_t>());
      }
      const Json& m = doc["paired"]["wall_p999"];
      if (!m.is_null())
        std::printf("  target: paired median p99.9 ratio %.3f <= 1.1: %s\n", m["median_ratio"].get<double>(),
                    m["median_ratio"].get<double>() <= 1.1 ? "met" : "NOT met");
    }
    if (samples.empty()) {
      std::printf("client that never reads: not measured (--stall-seconds 0)\n");
    } else {
      const Json& s = doc["stalled_client"];
      std::printf("client that never reads, %zu s (queue %zu KiB): RSS %.1f MiB at 1 s, %.1f at %.0f s, %.1f at the end (max %.1f); growth after %.0f s "
                  "%+.2f MiB; %llu stalled clients, %llu dropped, %llu frames dropped\n",
                  samples.size(), stall_queue_kib, s["rss_first_mib"].get<double>(), s["rss_at_ref_mib"].get<double>(), s["ref_s"].get<double>(),
                  s["rss_last_mib"].get<double>(), s["rss_max_mib"].get<double>(), s["ref_s"].get<double>(), s["growth_after_ref_mib"].get<double>(),
                  static_cast<unsigned long long>(stalled_clients), static_cast<unsigned long long>(ss.clients_dropped),
                  static_cast<unsigned long long>(ss.frames_dropped));
    }
  }
  return clients_failed == 0 ? 0 : 1;
}

const vf2bench::Registrar kViewerRegistrar{
    "viewer",
    "the control tick with 0 and K viewer clients in alternating pairs (wall and CPU time); memory with a client that never reads",
    run_viewer_bench};

}  // namespace
