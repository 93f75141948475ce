// vf2d — the vf2 controller daemon.
//   vf2d --board sim --scenario ibeam-blast [--out DIR] [--quick] [--seed N]   the main job, anywhere
//   vf2d --board bridge_pc --store DIR --map FILE [--check]                     the bridge site (signed bundle)
//   vf2d --board bridge_pc --config FILE --dev-unsigned-config --map FILE       a test bench: unsigned, no blasting
//   either board: --view-port PORT (the operator's page and the Foxglove WebSocket protocol; 0 = off),
//   --record FILE.mcap (the view's channels recorded); the sim: --realtime (paced at 1 kHz of wall time)
// SIGINT/SIGTERM perform a category 1 stop, then the daemon exits. Exit code: 0 ok, 1 a safety
// violation or failed check, 2 usage.
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <vector>
#include <chrono>
#include <thread>

#include <zlib.h>
#include <fstream>
#include <sstream>

#include "vf2/board/file_system.hpp"
#include "vf2/boards/bridge_pc.hpp"
#include "vf2/hil/scenario.hpp"
#include "vf2/boards/site_config.hpp"
#include "vf2/config/config.hpp"
#include "vf2/rtos/monotonic_clock.hpp"
#include "vf2/runtime/operator_requests.hpp"
#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/tools/cli_main.hpp"
#include "vf2/version.hpp"
#include "vf2/viewer/mcap_recorder.hpp"
#include "vf2/viewer/view_server.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// telemetry.csv → telemetry.csv.gz (zlib, ~10× smaller), the plain file removed. false (and the CSV
// kept) when anything fails, with the reason in `error`.
bool gzip_file(const std::string& from, const std::string& to, std::string& error) {
  std::FILE* in = std::fopen(from.c_str(), "rb");
  if (in == nullptr) {
    error = "cannot read " + from + ": " + std::strerror(errno);
    return false;
  }
  gzFile out = gzopen(to.c_str(), "wb6");
  if (out == nullptr) {
    std::fclose(in);
    error = "cannot create " + to + ": " + std::strerror(errno);
    return false;
  }
  std::vector<char> buf(1 << 20);
  bool ok = true;
  for (std::size_t n; ok && (n = std::fread(buf.data(), 1, buf.size(), in)) > 0;)
    ok = gzwrite(out, buf.data(), static_cast<unsigned>(n)) == static_cast<int>(n);
  ok = ok && std::ferror(in) == 0;
  std::fclose(in);
  ok = gzclose(out) == Z_OK && ok;
  if (!ok) {
    error = "compressing " + from + " into " + to + " failed";
    std::remove(to.c_str());
    return false;
  }
  std::remove(from.c_str());
  return true;
}

// The operator's view of either board: the snapshot the control task writes, the live server
// (--view-port) and the MCAP recording (--record). Lives for the whole run.
struct View {
  std::string record;  // "" = no recording
  std::string record_compression = "zstd";  // --record-compression / [viewer] record_compression: zstd | none
  bool wait_for_viewer = false;
  vf2::viewer::ViewServerConfig server;
  vf2::runtime::ViewPublisher publisher{33'333'333};  // a recorded snapshot every 33 ms of the tick clock (30 Hz)
  std::unique_ptr<vf2::viewer::ViewServer> live;
  std::unique_ptr<vf2::viewer::McapRecorder> recorder;
  [[nodiscard]] bool wanted() const { return server.port != 0 || !record.empty(); }
  // false (and the reason on stderr) when the server or the file cannot start.
  bool start() {
    std::string error;
    if (!record.empty()) {
      recorder = std::make_unique<vf2::viewer::McapRecorder>(publisher);
      vf2::viewer::McapOptions mcap;
      if (!vf2::viewer::parse_mcap_compression(record_compression, mcap.compression, error) || !recorder->open(record, error, mcap)) {
        std::fprintf(stderr, "vf2d: %s\n", error.c_str());
        return false;
      }
      recorder->start(server.cpu);  // the recorder stands with the viewer, off the control thread's CPU
    }
    if (server.port != 0) {
      live = std::make_unique<vf2::viewer::ViewServer>(publisher, server);
      if (!live->start(error)) {
        std::fprintf(stderr, "vf2d: viewer: %s\n", error.c_str());
        return false;
      }
      std::printf("vf2d: operator view at %s (Foxglove WebSocket ws://%s:%u)\n", live->url().c_str(), server.bind.c_str(),
                  static_cast<unsigned>(live->port()));
      std::fflush(stdout);
      // --view-wait: the run starts once a viewer is connected (at most 60 s), so nothing is missed.
      for (int i = 0; wait_for_viewer && i < 600 && live->stats().clients_connected == 0 && !g_stop.load(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return true;
  }
  // Stops the server and closes the recording; false when the recording is incomplete.
  bool finish() {
    bool ok = true;
    if (live) {
      const auto st = live->stats();
      live->stop();
      std::printf("  viewer                %llu client(s), %llu frames sent, %llu dropped (slow clients), %llu client(s) dropped\n",
                  static_cast<unsigned long long>(st.clients_total), static_cast<unsigned long long>(st.frames_sent),
                  static_cast<unsigned long long>(st.frames_dropped), static_cast<unsigned long long>(st.clients_dropped));
    }
    if (recorder) {
      const vf2::viewer::McapRecordSummary r = recorder->finish();
      std::printf("  MCAP recording        %s (%llu messages, %llu snapshots, %llu dropped)%s%s\n", r.path.c_str(),
                  static_cast<unsigned long long>(r.messages), static_cast<unsigned long long>(r.snapshots),
                  static_cast<unsigned long long>(r.dropped), r.error.empty() ? "" : " INCOMPLETE: ", r.error.c_str());
      ok = r.error.empty() && r.dropped == 0;
    }
    return ok;
  }
};

int run_sim(const std::string& scenario, std::string out, bool quick, std::uint64_t seed, bool status, bool keep_csv,
            View& view, bool realtime) {
  // By default a run gets its own folder under ./runs (git-ignored), never the current folder itself.
  if (out.empty()) out = (std::filesystem::path("runs") / (scenario + "-" + vf2::rtos::utc_time_text(vf2::rtos::kUtcCompact))).string();
  const vf2::hil::ScenarioInfo* info = vf2::hil::find_scenario(scenario);
  if (info == nullptr) {
    std::fprintf(stderr, "vf2d: unknown scenario '%s'; known:", scenario.c_str());
    for (const auto& s : vf2::hil::scenarios()) std::fprintf(stderr, " %s", s.name.c_str());
    std::fprintf(stderr, "\n");
    return 2;
  }
  vf2::hil::ScenarioOptions opt;
  opt.out_dir = out;
  opt.quick = quick;
  opt.seed = seed;
  opt.live_status = status;
  opt.stop_requested = &g_stop;
  opt.realtime = realtime;
  if (view.wanted()) {
    if (!view.start()) return 1;
    opt.view = &view.publisher;
  }
  vf2::hil::ScenarioSummary sum;
  try {
    sum = info->run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vf2d: scenario %s could not run: %s\n", scenario.c_str(), e.what());
    (void)view.finish();
    return 1;
  }
  std::string csv_note;
  if (!keep_csv && !sum.telemetry_csv.empty() && std::filesystem::exists(sum.telemetry_csv)) {
    std::string error;
    const std::string gz = sum.telemetry_csv + ".gz";
    if (gzip_file(sum.telemetry_csv, gz, error)) {
      sum.telemetry_csv = gz;
      csv_note = " (compressed; --csv keeps it plain)";
    } else {
      std::fprintf(stderr, "vf2d: %s: the plain CSV is kept\n", error.c_str());
    }
  }
  if (!vf2::hil::write_summary_json(sum, sum.summary_json)) {
    std::fprintf(stderr, "vf2d: cannot write %s\n", sum.summary_json.c_str());
    sum.passed = false;
  }
  std::printf("%s", vf2::hil::format_summary(sum).c_str());
  std::printf("  telemetry CSV         %s%s\n  JSON summary          %s\n", sum.telemetry_csv.c_str(), csv_note.c_str(),
              sum.summary_json.c_str());
  const bool view_ok = view.finish();
  return sum.passed && view_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vf2d — the vf2 haptic teleoperation controller"};
  app.set_version_flag("--version", vf2::version_line("vf2d"), "print the version, the commit and the build type, and exit");
  std::string board = "sim", scenario = "ibeam-blast", out, config, store, map,
              pubkey = "/etc/vf2/trusted.pub";  // the same default as vf2ctl
  bool quick = false, no_status = false, list = false;
  std::uint64_t seed = 1;
  app.add_option("--board", board, "sim (mocks, lockstep) or bridge_pc (the real devices)")
      ->check(CLI::IsMember({"sim", "bridge_pc"}));
  app.add_option("--scenario", scenario, "sim: the scenario to run");
  app.add_option("--out", out, "sim: the run folder (default runs/<scenario>-<UTC time>/ under the current folder)");
  bool keep_csv = false;
  app.add_flag("--csv", keep_csv, "sim: keep the full telemetry.csv (default: compressed to telemetry.csv.gz)");
  app.add_flag("--quick", quick, "sim: the short variant (CI)");
  app.add_option("--seed", seed, "sim: seed of the simulated operator and scene");
  app.add_flag("--list-scenarios", list, "list the sim scenarios");
  app.add_option("--config", config, "bridge_pc: unsigned configuration file (refused without --dev-unsigned-config)");
  app.add_option("--store", store, "bridge_pc: flash store directory (takes its active slot)");
  app.add_option("--map", map, "bridge_pc: vf2 map file of the structure");
  std::string path;
  app.add_option("--path", path, "bridge_pc: PathFollow path file (vf2-path 1, see config/paths/)");
  app.add_option("--pubkey", pubkey, "bridge_pc: the trusted Ed25519 public key (PREFIX.pub) for --store bundles");
  bool dev_unsigned = false, check = false;
  std::string telemetry_dir;
  app.add_flag("--dev-unsigned-config", dev_unsigned,
               "bridge_pc: allow --config FILE (unsigned) on a test bench; logged, shown, blast valve disabled");
  app.add_flag("--check", check, "bridge_pc: open every configured device once, one line each; exit 0 only if all are ready");
  app.add_option("--telemetry-dir", telemetry_dir,
                 "bridge_pc: where session folders (telemetry.csv, vf2d.log, summary.json) go (default /var/lib/vf2/telemetry)");
  app.add_flag("--no-status", no_status, "no live status line");
  View view;
  auto* view_port = app.add_option("--view-port", view.server.port,
                                   "the operator's page and the Foxglove WebSocket protocol v1 on this TCP port (0 = off; "
                                   "bridge_pc default: [viewer] port)");
  auto* view_bind = app.add_option("--view-bind", view.server.bind,
                                   "address the viewer listens on (default 127.0.0.1 or [viewer] bind; any other needs a token)");
  auto* view_token = app.add_option("--view-token", view.server.token, "token a viewer must present (?token= or Authorization: Bearer)");
  auto* view_rate = app.add_option("--view-rate", view.server.rate_hz, "viewer messages per second per client (default 30)");
  app.add_option("--view-allow-origin", view.server.allowed_origins, "an extra page Origin allowed to connect (e.g. Foxglove's)");
  std::size_t queue_kib = view.server.max_queue_bytes >> 10;
  app.add_option("--view-queue-kib", queue_kib, "per-client send queue (KiB); a frame that does not fit is dropped, a client full for 5 s is disconnected")
      ->check(CLI::Range(std::size_t{64}, std::size_t{1} << 20));
  app.add_option("--record", view.record, "write the view's channels to this MCAP file (Foxglove, Lichtblick, @mcap/core)");
  auto* record_compression = app.add_option("--record-compression", view.record_compression,
                                            "compression of the MCAP file's chunks: zstd (default) or none ([viewer] record_compression)")
                                 ->check(CLI::IsMember({"zstd", "none"}));
  auto* view_cpu = app.add_option("--view-cpu", view.server.cpu,
                                  "pin the viewer's and the recorder's threads to this CPU, away from the control thread's (-1 = not pinned; "
                                  "[viewer] cpu)")
                       ->check(CLI::Range(-1, 1023));
  app.add_flag("--view-wait", view.wait_for_viewer, "start the run once a viewer is connected (at most 60 s)");
  bool realtime = false;
  app.add_flag("--realtime", realtime, "sim: pace the simulation at 1 kHz of wall time (watchable); default lockstep, as fast as it runs");
  if (const auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;  // --help, usage error
  view.server.max_queue_bytes = queue_kib << 10;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (list) {
    for (const auto& s : vf2::hil::scenarios()) std::printf("%-16s %s\n", s.name.c_str(), s.description.c_str());
    return 0;
  }
  if (board == "sim") return run_sim(scenario, out, quick, seed, !no_status, keep_csv, view, realtime);
  if (realtime) {
    std::fprintf(stderr, "vf2d: --realtime is for the sim board (the bridge PC always runs in real time)\n");
    return 2;
  }

  vf2::boards::SiteRequest req;
  req.config_file = config;
  req.development_override = dev_unsigned || check;  // --check only opens the devices: nothing can move
  req.store_dir = store;
  req.pubkey_path = pubkey;
  vf2::board::PosixFileSystem files;
  std::string error;
  const auto site = vf2::boards::resolve_site_config(files, req, error);
  if (!site) {
    std::fprintf(stderr, "vf2d: %s\n", error.c_str());
    return config.empty() && store.empty() ? 2 : 1;
  }
  // The configuration's [viewer], where the command line does not say otherwise.
  {
    const vf2::config::LoadResult loaded = vf2::config::load_config(site->config_text, site->config_name);
    const vf2::config::ViewerConfig& vc = loaded.config.viewer;
    if (view_port->count() == 0) view.server.port = static_cast<std::uint16_t>(vc.port);
    if (view_bind->count() == 0) view.server.bind = vc.bind;
    if (view_token->count() == 0) view.server.token = vc.token;
    if (view_rate->count() == 0) view.server.rate_hz = vc.rate_hz;
    if (view_cpu->count() == 0) view.server.cpu = static_cast<int>(vc.cpu);
    if (record_compression->count() == 0) view.record_compression = vc.record_compression;
  }
  vf2::boards::BridgePcOptions opt;
  opt.site = *site;
  opt.map_path = map;
  opt.path_file = path;
  opt.telemetry_dir = telemetry_dir;
  opt.check_only = check;
  opt.stop_requested = &g_stop;
  opt.status_line = !no_status;
  // The operator's requests arrive on the viewer's port (POST /api/request/<name>: the page, vf2ctl session).
  vf2::runtime::OperatorRequests requests;
  view.server.requests = &requests;
  opt.requests = &requests;
  if (view.wanted() && !check) {
    if (!view.start()) return 1;
    opt.view = &view.publisher;
  }
  const int rc = vf2::boards::run_bridge_pc(opt);
  const bool view_ok = view.finish();
  return rc == 0 && !view_ok ? 1 : rc;
}
