// vf2bench viewer: does the operator's view cost the control tick anything?
//
//   vf2bench viewer [--seconds N] [--rounds R] [--clients K] [--stall-seconds S] [--priority P] [--json]
//
// The sim board's whole tick (scenario script, mocks, ControlApp with the ViewPublisher's snapshot) runs
// on a RealtimeRunner at 1 kHz of wall time (SCHED_FIFO P when granted); the viewer server (tools/viewer)
// runs beside it on its own thread, as in vf2d. Phases, alternated in R rounds of N/R s each so slow
// drifts of the machine's load fall on both: 0 clients, then K clients (threads in this process, each a
// WebSocket client subscribed to every channel, reading everything). Measured per phase: the tick's
// compute time (end − wake) p50/p99/p99.9/max and the runner's overruns; the target is p99.9 with K
// clients / p99.9 with none ≤ 1.1. Then S s with one client that subscribes to everything and never
// reads: the process's resident memory sampled every second must stay flat (the server's per-client queue
// is bounded and the client is disconnected after 5 s full).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/histogram.hpp"
#include "vf2/rtos/monotonic_clock.hpp"
#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/tools/cli_main.hpp"
#include "vf2/viewer/view_server.hpp"

namespace {

using vf2::hal::Nanoseconds;
constexpr Nanoseconds kMs = vf2::hal::kNsPerMs;

// A WebSocket client of the Foxglove protocol: handshake, subscribe to channels 1..7, then read (or not).
class Client {
 public:
  Client(std::uint16_t port, bool reads) : reads_(reads) {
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
    if (reads_) reader_ = std::thread([this] {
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

// The sim board's tick on the real-time thread: the world's lockstep step (its ManualClock advances one
// period per call), the same work as vf2d's tick.
struct WorldTask final : vf2::rtos::Task {
  vf2::hil::SimWorld* world = nullptr;
  void tick(Nanoseconds) override { world->step_once(); }
};

struct Phase {
  vf2::rtos::Histogram compute{1000, 20'000};  // 1 µs buckets, 20 ms range
  std::uint64_t overruns = 0, cycles = 0;
  std::string sched;
};

double rss_mib() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

int run_viewer_bench(int argc, char** argv) {
  double seconds = 20, stall_seconds = 30;
  int rounds = 4, clients = 4, priority = 80;
  bool json = false;
  CLI::App app{"The control tick with 0 and K viewer clients, and memory with a client that never reads"};
  app.add_option("--seconds", seconds, "seconds of each of the two phases (split into rounds)")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--rounds", rounds, "alternate the phases in R slices")->check(CLI::Range(1, 100));
  app.add_option("--clients", clients, "clients in the second phase")->check(CLI::Range(1, 16));
  app.add_option("--stall-seconds", stall_seconds, "seconds with one client that never reads")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--priority", priority, "SCHED_FIFO priority of the tick (0 = SCHED_OTHER)")->check(CLI::Range(0, 99));
  app.add_flag("--json", json, "print one JSON document");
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
  vf2::viewer::ViewServer server(view);
  std::string error;
  if (!server.start(error)) {
    std::fprintf(stderr, "vf2bench viewer: %s\n", error.c_str());
    return 1;
  }
  WorldTask task;
  task.world = &world;
  auto slice = [&](Phase& p, double s) {
    vf2::rtos::RealtimeRunnerConfig rc;
    rc.schedule.period = kMs;
    rc.schedule.histogram_bucket = 1000;
    rc.schedule.histogram_buckets = 20'000;
    rc.thread.priority = priority;
    rc.thread.name = "vf2bench-view";
    vf2::rtos::RealtimeRunner runner(task, rc);
    runner.start();
    vf2::rtos::sleep_until(vf2::rtos::monotonic_now() + static_cast<Nanoseconds>(s * 1e9));
    runner.stop();
    const auto st = runner.stats();
    p.overruns += st.counters.overruns;
    p.cycles += st.counters.cycles;
    p.compute.merge(runner.accounting()->compute());
    p.sched = runner.report().describe();
  };
  Phase none, some;
  std::uint64_t client_bytes = 0;
  for (int r = 0; r < rounds; ++r) {
    slice(none, seconds / rounds);
    std::vector<std::unique_ptr<Client>> cs;
    for (int i = 0; i < clients; ++i) cs.push_back(std::make_unique<Client>(server.port(), true));
    slice(some, seconds / rounds);
    for (const auto& c : cs) client_bytes += c->bytes();
  }
  // A client that never reads.
  std::vector<double> rss;
  std::uint64_t max_queued = 0;
  {
    Client stalled(server.port(), false);
    vf2::rtos::RealtimeRunnerConfig rc;
    rc.schedule.period = kMs;
    rc.thread.priority = priority;
    vf2::rtos::RealtimeRunner runner(task, rc);
    runner.start();
    for (int s = 0; s < static_cast<int>(stall_seconds); ++s) {
      vf2::rtos::sleep_until(vf2::rtos::monotonic_now() + 1'000 * kMs);
      rss.push_back(rss_mib());
      max_queued = std::max<std::uint64_t>(max_queued, server.stats().queued_bytes);
    }
    runner.stop();
  }
  const auto ss = server.stats();
  server.stop();
  (void)world.telemetry->finish();

  const auto a = none.compute.summary(), b = some.compute.summary();
  const double ratio = a.p999 > 0 ? static_cast<double>(b.p999) / static_cast<double>(a.p999) : 0.0;
  const double rss_first = rss.empty() ? 0 : rss.front(), rss_last = rss.empty() ? 0 : rss.back();
  double rss_max = 0;
  for (double v : rss) rss_max = std::max(rss_max, v);
  auto us = [](Nanoseconds v) { return static_cast<double>(v) * 1e-3; };
  if (json) {
    // Nothing measured is null, never 0.
    char ratio_text[32] = "null";
    if (a.p999 > 0) std::snprintf(ratio_text, sizeof ratio_text, "%.3f", ratio);
    std::printf("{\"machine\": \"%s\", \"sched\": \"%s\", \"seconds_per_phase\": %g, \"rounds\": %d, \"clients\": %d,\n"
                " \"no_clients\": {\"p50_us\": %.1f, \"p99_us\": %.1f, \"p999_us\": %.1f, \"max_us\": %.1f, \"overruns\": %" PRIu64 ", \"ticks\": %" PRIu64 "},\n"
                " \"with_clients\": {\"p50_us\": %.1f, \"p99_us\": %.1f, \"p999_us\": %.1f, \"max_us\": %.1f, \"overruns\": %" PRIu64 ", \"ticks\": %" PRIu64 ", \"bytes_read\": %" PRIu64 "},\n"
                " \"ratio_p999\": %s, \"target_ratio\": 1.1,\n",
                vf2bench::machine_description().c_str(), none.sched.c_str(), seconds, rounds, clients, us(a.p50), us(a.p99), us(a.p999), us(a.max),
                none.overruns, none.cycles, us(b.p50), us(b.p99), us(b.p999), us(b.max), some.overruns, some.cycles, client_bytes, ratio_text);
    if (rss.empty())
      std::printf(" \"stalled_client\": null}\n");
    else
      std::printf(" \"stalled_client\": {\"seconds\": %zu, \"rss_first_mib\": %.1f, \"rss_last_mib\": %.1f, \"rss_max_mib\": %.1f, \"max_queued_bytes\": %" PRIu64 ", \"clients_dropped\": %" PRIu64 ", \"frames_dropped\": %" PRIu64 "}}\n",
                  rss.size(), rss_first, rss_last, rss_max, max_queued, ss.clients_dropped, ss.frames_dropped);
  } else {
    std::printf("tick (compute, %s), %g s per phase in %d rounds:\n", none.sched.c_str(), seconds, rounds);
    std::printf("  0 clients  p50 %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us  overruns %" PRIu64 " of %" PRIu64 " ticks\n",
                us(a.p50), us(a.p99), us(a.p999), us(a.max), none.overruns, none.cycles);
    std::printf("  %d clients  p50 %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us  overruns %" PRIu64 " of %" PRIu64 " ticks (%.1f MB read)\n",
                clients, us(b.p50), us(b.p99), us(b.p999), us(b.max), some.overruns, some.cycles, static_cast<double>(client_bytes) / 1e6);
    std::printf("  p99.9 ratio %.3f (target <= 1.1): %s\n", ratio, a.p999 > 0 ? (ratio <= 1.1 ? "met" : "NOT met") : "not measured");
    if (rss.empty()) std::printf("client that never reads: not measured (--stall-seconds 0)\n");
    else
      std::printf("client that never reads, %zu s: RSS %.1f MiB at 1 s, %.1f MiB at the end, max %.1f MiB; server queue max %.2f MiB; "
                  "%" PRIu64 " client(s) dropped, %" PRIu64 " frames dropped\n",
                  rss.size(), rss_first, rss_last, rss_max, static_cast<double>(max_queued) / (1024.0 * 1024.0), ss.clients_dropped, ss.frames_dropped);
  }
  return 0;
}

const vf2bench::Registrar kViewerRegistrar{
    "viewer", "the control tick with 0 and K viewer clients; memory with a client that never reads (--seconds --clients --json)",
    run_viewer_bench};

}  // namespace
