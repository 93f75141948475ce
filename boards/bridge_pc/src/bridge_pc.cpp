#include "vf2/boards/bridge_pc.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "vf2/board/content_hash.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/board/telemetry_files.hpp"
#include "vf2/config/descriptor_spec.hpp"
#include "vf2/config/path_file.hpp"
#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/drivers/estop_can/socketcan_channel.hpp"
#include "vf2/drivers/estop_can/socketpair_can_channel.hpp"
#include "vf2/drivers/falcon/fd_ftdi_link.hpp"
#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/drivers/falcon/libftdi_link.hpp"
#include "vf2/drivers/serial/serial_factory.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/rtos/monotonic_clock.hpp"
#include "vf2/rtos/telemetry.hpp"
#include "vf2/runtime/control_app.hpp"
#include "vf2/runtime/operator_requests.hpp"
#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/version.hpp"

namespace vf2::boards {

namespace {

// The transports, chosen by the configuration; everything above them is the same composition whichever
// is used. The real ones (libftdi1, SocketCAN) are the defaults; "fd:N" is a descriptor inherited from a
// host-side mock in another process (config/descriptor_spec.hpp). `fd` is the descriptor to take:
// the configured one for the board, a duplicate for a check (its link closes it again).
std::unique_ptr<hal::FtdiLink> make_falcon_link(const config::FalconConfig& fc, int fd) {
  if (config::inherited_fd(fc.device) >= 0) return std::make_unique<drivers::falcon::FdFtdiLink>(fd);
  drivers::falcon::LibFtdiOptions fo;
  fo.serial_number = fc.serial_number;
  fo.usb_read_timeout_ms = static_cast<int>(fc.io.usb_read_timeout_ms);
  return std::make_unique<drivers::falcon::LibFtdiLink>(fo);
}

std::unique_ptr<hal::CanChannel> make_safety_channel(const config::SafetyIoConfig& sc, int fd) {
  if (config::inherited_fd(sc.interface) < 0) return std::make_unique<drivers::estop_can::SocketCanChannel>(sc.interface);
  auto ch = std::make_unique<drivers::estop_can::SocketpairCanChannel>();
  if (!ch->adopt_inherited(fd))
    throw std::runtime_error("safety_io: interface " + sc.interface + ": " + ch->last_error() +
                             " (start vf2d under `vf2hil mock-safety-node --fd " + sc.interface.substr(3) + " …`)");
  return ch;
}

std::string falcon_name(const config::FalconConfig& fc) {
  if (config::inherited_fd(fc.device) >= 0) return "Falcon (" + fc.device + ", an inherited socketpair)";
  return "Falcon (USB" + (fc.serial_number.empty() ? std::string(", first found") : ", serial " + fc.serial_number) + ")";
}

std::string safety_bus_name(const config::SafetyIoConfig& sc) {
  return config::inherited_fd(sc.interface) >= 0 ? sc.interface + " (an inherited socketpair)" : "CAN interface " + sc.interface;
}

}  // namespace

BridgePcBoard::BridgePcBoard(const config::Config& cfg) {
  ftdi_ = make_falcon_link(cfg.falcon, config::inherited_fd(cfg.falcon.device));
  kept_ftdi_ = std::make_unique<KeptFtdiLink>("Falcon", *ftdi_);
  haptic_ = std::make_unique<drivers::falcon::FalconDevice>(*kept_ftdi_, cfg.falcon);
  serial_ = drivers::serial::make_serial_stream(cfg.robot_link.port, cfg.robot_link.baud, cfg.robot_link.backend);
  if (!serial_) throw std::runtime_error("robot_link: no serial backend for port '" + cfg.robot_link.port + "'");
  kept_serial_ = std::make_unique<KeptByteStream>("robot link " + cfg.robot_link.port, *serial_);
  robot_ = std::make_unique<drivers::denso::DensoLink>(*kept_serial_, cfg.robot_link);
  can_ = make_safety_channel(cfg.safety_io, config::inherited_fd(cfg.safety_io.interface));
  kept_can_ = std::make_unique<KeptCanChannel>("safety node on " + cfg.safety_io.interface, *can_);
  safety_ = std::make_unique<drivers::estop_can::SafetyIoNode>(*kept_can_, cfg.safety_io);
}

BridgePcBoard::~BridgePcBoard() = default;

std::vector<DeviceCheck> check_devices(const config::Config& cfg) {
  std::vector<DeviceCheck> out;
  {
    DeviceCheck d;
    d.device = "robot link " + cfg.robot_link.port + " (" + std::to_string(cfg.robot_link.baud) + " baud)";
    auto stream = drivers::serial::make_serial_stream(cfg.robot_link.port, cfg.robot_link.baud, cfg.robot_link.backend);
    if (!stream) {
      d.why = "no serial backend can open '" + cfg.robot_link.port + "'";
    } else if (stream->open() != hal::StreamError::Ok) {
      d.why = stream->detail().empty() ? std::string("open failed") : std::string(stream->detail());
    } else {
      d.ready = true;
      stream->close();
    }
    out.push_back(d);
  }
  {
    DeviceCheck d;
    d.device = "safety node " + std::to_string(cfg.safety_io.node_id) + " on " + safety_bus_name(cfg.safety_io);
    // An inherited descriptor is checked on a duplicate: the check must not take the daemon's end.
    const int fd = config::inherited_fd(cfg.safety_io.interface);
    try {
      if (fd >= 0 && !drivers::falcon::check_inherited_seqpacket(fd, d.why)) throw std::runtime_error(d.why);
      const auto can = make_safety_channel(cfg.safety_io, fd >= 0 ? ::dup(fd) : -1);
      const hal::CanStatus st = can->open();
      if (st != hal::CanStatus::Ok) {
        d.why = std::string(hal::to_string(st)) + ": " + can->last_error();
      } else {
        d.ready = true;
        can->close();
      }
    } catch (const std::exception& e) {
      d.why = e.what();
    }
    out.push_back(d);
  }
  {
    DeviceCheck d;
    d.device = falcon_name(cfg.falcon);
    const int fd = config::inherited_fd(cfg.falcon.device);
    const auto link = make_falcon_link(cfg.falcon, fd >= 0 ? ::dup(fd) : -1);
    if (fd >= 0 && !drivers::falcon::check_inherited_seqpacket(fd, d.why)) {
      // the descriptor itself named (not its failed duplicate)
    } else if (link->open() != hal::LinkStatus::Ok) {
      d.why = link->last_error();
      if (d.why.empty()) d.why = "open failed";
    } else {
      d.ready = true;
      link->close();
    }
    out.push_back(d);
  }
  return out;
}

std::string format_device_check(const DeviceCheck& d) {
  return d.device + ": " + (d.ready ? std::string("ready") : "FAILED: " + d.why);
}

namespace {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) { o += ' '; continue; }
    o += c;
  }
  return o + "\"";
}

// Every telemetry segment names the build that wrote it: a comment line before its CSV header
// ("# vf2d 0.1.0 (commit …, Release)"); readers skip '#' lines (vf2hil plot does).
class ProvenanceSink final : public rtos::TelemetrySink {
 public:
  ProvenanceSink(rtos::TelemetrySink& inner, const std::string& line) : inner_(inner), line_("# " + line + "\n") {}
  void begin(std::string_view header) override { inner_.begin(line_ + std::string(header)); }
  bool write_row(std::string_view row) override { return inner_.write_row(row); }
  bool end(std::string_view footer) override { return inner_.end(footer); }

 private:
  rtos::TelemetrySink& inner_;
  std::string line_;
};

// What the monitor says about each device, from the control task's published codes (DeviceStatus).
struct DeviceView {
  std::string name;
  std::string problem;  // "" = ok
};

std::vector<DeviceView> view_devices(const runtime::DeviceStatus& d, const config::Config& cfg) {
  std::vector<DeviceView> v(3);
  v[0].name = "robot link " + cfg.robot_link.port;
  const auto open = static_cast<hal::LinkResult>(d.robot_open.load(std::memory_order_relaxed));
  const auto health = static_cast<hal::LinkHealth>(d.robot_health.load(std::memory_order_relaxed));
  if (open != hal::LinkResult::Ok) v[0].problem = std::string("cannot open: ") + hal::to_string(open) + " (retrying)";
  else if (health == hal::LinkHealth::Silent) v[0].problem = "no reply from the robot controller (silent)";
  else if (health != hal::LinkHealth::Healthy) v[0].problem = hal::to_string(health);
  v[1].name = "safety node on " + cfg.safety_io.interface;
  const auto ss = static_cast<hal::SafetyIoStatus>(d.safety_status.load(std::memory_order_relaxed));
  if (ss != hal::SafetyIoStatus::Ok) v[1].problem = std::string(hal::to_string(ss)) + " (retrying)";
  else if (!d.safety_heartbeat.load(std::memory_order_relaxed))
    v[1].problem = "no heartbeat from node " + std::to_string(cfg.safety_io.node_id);
  v[2].name = "Falcon";
  const auto hs = static_cast<hal::HapticState>(d.haptic_state.load(std::memory_order_relaxed));
  const auto hr = static_cast<hal::HapticResult>(d.haptic_result.load(std::memory_order_relaxed));
  // The last result, not the state: a missing device cycles Unconfigured → Fault → Unconfigured.
  if (hs != hal::HapticState::Active)
    v[2].problem = hr != hal::HapticResult::Ok && hr != hal::HapticResult::Pending
                       ? std::string("not ready: ") + hal::to_string(hr) + " (retrying)"
                       : std::string("starting (") + hal::to_string(hs) + ")";
  return v;
}

}  // namespace

int run_bridge_pc(const BridgePcOptions& opt) {
  const config::LoadResult loaded = config::load_config(opt.site.config_text, opt.site.config_name);
  std::fputs(loaded.diagnostics.to_string().c_str(), stderr);
  if (!loaded.ok()) {
    std::fprintf(stderr, "vf2d: %s is invalid: refusing to arm\n", opt.site.config_name.c_str());
    return 1;
  }
  for (const auto& w : opt.site.warnings) std::fprintf(stderr, "vf2d: WARNING: %s\n", w.c_str());
  if (opt.check_only) {
    bool all = true;
    for (const DeviceCheck& d : check_devices(loaded.config)) {
      std::printf("%s\n", format_device_check(d).c_str());
      all = all && d.ready;
    }
    std::printf("vf2d --check: %s\n", all ? "all devices ready" : "NOT all devices ready");
    return all ? 0 : 1;
  }
  const bool dev = opt.site.development_override;
  if (dev)
    std::fprintf(stderr, "vf2d: DEVELOPMENT OVERRIDE: running the UNSIGNED configuration %s; the blast valve stays disabled\n",
                 opt.site.config_name.c_str());
  const std::string map_path = !opt.map_path.empty() ? opt.map_path : loaded.config.map_file.file;
  if (map_path.empty()) {
    std::fprintf(stderr, "vf2d: no map ([map] file or --map FILE): without the structure's point cloud the robot must not move\n");
    return 1;
  }
  field::MapExchange maps;
  field::MapExchange restricted_maps;  // the map's restricted points (issue 20): the stream field and the valve interlock
  std::size_t restricted_count = 0;
  std::unique_ptr<CoverageMap> coverage;  // the map's blast points' coverage (issue 20), read after the run
  std::string map_id;
  try {
    const board::MapFile mf = load_site_map(opt.site, loaded.config, map_path);
    map_id = "blake2b-256:" + board::to_hex(mf.hash);
    // The configuration's own grid and capacity, so the control task's check (AppParams::check_map_grid)
    // holds for this map and for any map swapped in later.
    auto map = std::make_unique<field::OccupancyMap>(loaded.config.map);
    const field::LoadReport rep = map->load(mf.points);
    if (rep.status != Status::Ok) throw std::runtime_error(rep.message);
    if (opt.view != nullptr) {
      std::vector<std::array<float, 3>> points(mf.points.size());
      for (std::size_t i = 0; i < points.size(); ++i) points[i] = {mf.points[i].x(), mf.points[i].y(), mf.points[i].z()};
      opt.view->set_map(points);
    }
    std::unique_ptr<field::OccupancyMap> first = std::move(map);
    (void)maps.publish(first);
    // The restricted points in a second, statically sized map on the same grid ([restricted] max_points).
    const std::vector<MapPoint> restricted = board::points_of_class(mf, field::MaterialClass::Restricted);
    if (!restricted.empty()) {
      field::MapConfig rc = loaded.config.map;
      rc.max_points = loaded.config.restricted.max_points;
      auto rmap = std::make_unique<field::OccupancyMap>(rc);
      const field::LoadReport rr = rmap->load(restricted);
      if (rr.status != Status::Ok)
        throw std::runtime_error("its restricted points: " + rr.message + " ([restricted] max_points)");
      restricted_count = rr.accepted;
      if (opt.view != nullptr) {  // drawn in their own colour (/vf2/coverage)
        std::vector<std::array<float, 3>> shown(restricted.size());
        for (std::size_t i = 0; i < shown.size(); ++i) shown[i] = {restricted[i].x(), restricted[i].y(), restricted[i].z()};
        opt.view->set_restricted(shown);
      }
      std::unique_ptr<field::OccupancyMap> rfirst = std::move(rmap);
      (void)restricted_maps.publish(rfirst);
    }
    // The blast points' coverage voxels ([coverage]): the dwell of the spot's footprint while the valve is open.
    const std::vector<MapPoint> blast = board::points_of_class(mf, field::MaterialClass::Blast);
    if (loaded.config.coverage.enabled && !blast.empty()) {
      coverage = std::make_unique<CoverageMap>(loaded.config.coverage);
      const CoverageLoadReport cr = coverage->load(blast);
      if (cr.status != Status::Ok) throw std::runtime_error("its blast points: " + cr.message + " ([coverage] max_voxels)");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vf2d: map %s: %s: refusing to arm\n", map_path.c_str(), e.what());
    return 1;
  }
  // Where the records go: the rotating telemetry segments of every session under the telemetry
  // directory (bounded in total), and a small folder per session (vf2d.log, summary.json).
  const std::string tdir_root = !opt.telemetry_dir.empty() ? opt.telemetry_dir : loaded.config.telemetry.dir;
  const std::string session_dir = (std::filesystem::path(tdir_root) / ("session-" + vf2::rtos::utc_time_text(vf2::rtos::kUtcCompact))).string();
  std::error_code ec;
  std::filesystem::create_directories(session_dir, ec);
  if (ec) {
    std::fprintf(stderr, "vf2d: telemetry directory %s: %s: refusing to run without a record\n", session_dir.c_str(),
                 ec.message().c_str());
    return 1;
  }
  std::FILE* log = std::fopen((std::filesystem::path(session_dir) / "vf2d.log").c_str(), "w");
  auto say = [&](const std::string& line) {
    std::fprintf(stderr, "%svf2d: %s\n", opt.status_line ? "\r\n" : "", line.c_str());
    if (log != nullptr) {
      std::fprintf(log, "%s %s\n", vf2::rtos::utc_time_text(vf2::rtos::kUtcCompact).c_str(), line.c_str());
      std::fflush(log);
    }
  };
  say(version_line("vf2d"));
  say("configuration " + opt.site.config_name + (dev ? " [DEVELOPMENT OVERRIDE: unsigned, blast valve disabled]" : " [signed]"));
  say("map " + map_path + " " + map_id + ", " + std::to_string(restricted_count) + " restricted points, " +
      (coverage ? std::to_string(coverage->size()) + " blast voxels for coverage" : std::string("no coverage (no blast points or [coverage] off)")));
  // Every device once at start, with the OS's own reason: the technician sees at once what is missing.
  for (const DeviceCheck& d : check_devices(loaded.config)) say(format_device_check(d));

  std::unique_ptr<BridgePcBoard> board;
  try {
    board = std::make_unique<BridgePcBoard>(loaded.config);
  } catch (const std::exception& e) {
    say(e.what());
    if (log != nullptr) std::fclose(log);
    return 1;
  }
  runtime::AppParams params = runtime::app_params_from(loaded);
  params.blast_valve_allowed = !dev;
  rtos::TelemetryRecorder telemetry(static_cast<std::size_t>(loaded.config.telemetry.ring_capacity));
  board::PosixFileSystem disk;
  std::unique_ptr<board::RotatingTelemetryFiles> files;
  std::unique_ptr<ProvenanceSink> provenance;
  std::string last_segment;
  std::set<std::string> earlier_segments;  // of the sessions before: this session's are the others
  const std::string csv = tdir_root + "/telemetry-*.csv";
  try {
    board::TelemetryFilesLimits lim;
    lim.segment_bytes = static_cast<std::uint64_t>(loaded.config.telemetry.segment_mib) << 20;
    lim.total_bytes = static_cast<std::uint64_t>(loaded.config.telemetry.total_mib) << 20;
    files = std::make_unique<board::RotatingTelemetryFiles>(disk, tdir_root, lim);
    for (const auto& seg : files->segments()) earlier_segments.insert(seg.name);
    if (!files->last_error().empty()) say("telemetry: " + files->last_error());
    provenance = std::make_unique<ProvenanceSink>(*files, version_line("vf2d"));
    telemetry.open(*provenance);
  } catch (const std::exception& e) {
    say(std::string("telemetry: ") + e.what() + ": refusing to run without a record");
    if (log != nullptr) std::fclose(log);
    return 1;
  }
  // The devices are opened (and re-opened after a loss) by the keeper's thread, before and while the
  // control task runs: a USB scan or a port open never costs the real-time loop its deadlines.
  DeviceKeeperOptions ko;
  ko.report = say;
  DeviceKeeper keeper(board->kept_devices(), ko);
  keeper.start();
  runtime::ControlApp app(params, board->haptic(), board->robot(), board->safety(), maps, &telemetry);
  app.set_view(opt.view);
  if (restricted_count > 0) app.set_restricted_maps(&restricted_maps);
  app.set_coverage(coverage.get());
  if (opt.view != nullptr) opt.view->set_coverage(coverage.get());  // the live view reads its status bytes
  // Before `coverage` is destroyed (declared after it: destroyed first), the view keeps its last picture.
  struct DetachCoverage {
    runtime::ViewPublisher* view;
    ~DetachCoverage() {
      if (view != nullptr) view->detach_coverage();
    }
  } detach_coverage{opt.view};
  if (!opt.path_file.empty()) {
    std::ifstream in(opt.path_file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    config::Diagnostics diag;
    const auto path = in ? config::parse_path_file(text.str(), opt.path_file, diag) : std::nullopt;
    if (!in) std::fprintf(stderr, "vf2d: cannot read the path file %s\n", opt.path_file.c_str());
    std::fputs(diag.to_string().c_str(), stderr);
    if (!path || app.load_path(path->waypoints.data(), path->waypoints.size()) != Status::Ok) {
      say("path " + opt.path_file + " refused: PathFollow is not available");
      keeper.stop();  // it reports through `say`: stopped before the log closes
      if (log != nullptr) std::fclose(log);
      return 1;
    }
  }
  rtos::RealtimeRunnerConfig rc;
  rc.schedule.period = static_cast<hal::Nanoseconds>(params.dt * 1e9);
  // The ControlApp is the runner's task: its overruns arrive through Task::begin_cycle on the
  // real-time thread before every tick, exactly as on the sim board.
  rtos::RealtimeRunner runner(app, rc);
  telemetry.start_writer();
  try {
    const rtos::RtReport rt = runner.start();
    say(std::string("control thread started: ") + (rt.fifo_granted ? "SCHED_FIFO " + std::to_string(rt.priority_granted) : "NOT real-time (SCHED_OTHER)") +
        (rt.memory_locked ? ", memory locked" : ", memory NOT locked") + (rt.degraded() ? " [degraded: " + rt.limits + "]" : ""));
  } catch (const std::exception& e) {
    say(std::string("the control thread cannot start: ") + e.what());
    keeper.stop();
    (void)telemetry.finish();
    if (log != nullptr) std::fclose(log);
    return 1;
  }
  bool stopping = false;
  std::vector<std::string> last_problem(3);
  std::vector<std::string> problems_seen;
  SafetyState said_state = app.state();
  while (true) {
    // The operator's requests reach the control task within 10 ms; the rest of the monitor runs every 100 ms.
    for (int i = 0; i < 10; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (opt.requests == nullptr) continue;
      if (const std::uint32_t bits = opt.requests->forward_to(app); bits != 0) {
        std::string names;
        for (const auto& [n, r] : runtime::kRequestNames)
          if ((bits & (1u << static_cast<unsigned>(r))) != 0) names += (names.empty() ? "" : ", ") + std::string(n);
        say("operator request: " + names + " (in state " + to_string(app.state()) + ")");
      }
    }
    // Every state change named in the log (the control task's state as the monitor samples it).
    if (const SafetyState now_state = app.state(); now_state != said_state) {
      say(std::string("state ") + to_string(said_state) + " -> " + to_string(now_state));
      said_state = now_state;
    }
    if (!stopping && opt.stop_requested != nullptr && opt.stop_requested->load()) {
      app.request(runtime::Request::Stop);
      stopping = true;
    }
    const SafetyState s = app.state();
    if (opt.view != nullptr) {
      const auto es = runner.stats();
      opt.view->note_timing(es.compute.p50, es.compute.p99, es.compute.max, es.counters.overruns);
    }
    // Each device named on every change (lost, back), on stderr and in the log.
    std::string failing;
    const std::vector<DeviceView> view = view_devices(app.devices(), loaded.config);
    for (std::size_t i = 0; i < view.size(); ++i) {
      if (view[i].problem != last_problem[i]) {
        say(view[i].name + ": " + (view[i].problem.empty() ? std::string("ready") : view[i].problem));
        if (!view[i].problem.empty()) problems_seen.push_back(view[i].name + ": " + view[i].problem);
        last_problem[i] = view[i].problem;
      }
      if (!view[i].problem.empty()) failing += (failing.empty() ? "" : ", ") + view[i].name;
    }
    if (opt.status_line) {
      const auto st = runner.stats();
      const double mc = app.stats().min_clearance;
      char clearance[32];
      if (mc < 1e8) std::snprintf(clearance, sizeof clearance, "%.1f mm", mc * 1e3);
      else std::snprintf(clearance, sizeof clearance, "not measured");
      std::fprintf(stderr, "\r%s%-12s overruns %llu  wake p99 %.1f us  step p99 %.1f us  min clearance %s  %s%s   ",
                   dev ? "[DEV UNSIGNED, NO BLAST] " : "", to_string(s), static_cast<unsigned long long>(st.counters.overruns),
                   static_cast<double>(st.wake_latency.p99) * 1e-3, static_cast<double>(st.compute.p99) * 1e-3, clearance,
                   failing.empty() ? "devices ok" : "DEVICE PROBLEM: ", failing.c_str());
    }
    if (stopping && (s == SafetyState::EStopLatched || s == SafetyState::Fault || s == SafetyState::Boot ||
                     s == SafetyState::Configured))
      break;
  }
  runner.stop();
  keeper.stop();  // the control task no longer runs: every device is closed
  const rtos::TelemetrySummary ts = telemetry.finish();
  if (!files->last_error().empty()) say("telemetry: " + files->last_error());
  if (!files->segments().empty()) last_segment = files->segments().back().name;
  const rtos::ExecutorStats es = runner.stats();
  const runtime::RunStats& st = app.stats();
  const std::uint64_t lost = ts.dropped + ts.write_errors + files->lost_rows();
  say(std::string("stopped in ") + to_string(app.state()) + "; telemetry " + std::to_string(ts.written - files->lost_rows()) +
      " records in " + csv + " (last segment " + last_segment + ")" + (lost == 0 ? "" : " (" + std::to_string(lost) + " LOST)"));
  // summary.json of the session: what a reader of the incident needs first.
  const std::string summary = (std::filesystem::path(session_dir) / "summary.json").string();
  if (std::FILE* f = std::fopen(summary.c_str(), "w")) {
    const BuildInfo& bi = build_info();
    std::fprintf(f, "{\n  \"vf2_version\": %s,\n  \"commit\": %s,\n  \"build_type\": %s,\n", json_string(bi.version).c_str(),
                 json_string(bi.commit).c_str(), json_string(bi.build_type).c_str());
    std::fprintf(f, "  \"board\": \"bridge_pc\",\n  \"configuration\": %s,\n  \"signed\": %s,\n  \"development_override\": %s,\n",
                 json_string(opt.site.config_name).c_str(), opt.site.bundle && opt.site.bundle->signature ? "true" : "false",
                 dev ? "true" : "false");
    std::fprintf(f, "  \"map\": %s,\n  \"map_hash\": %s,\n  \"final_state\": %s,\n  \"ticks\": %llu,\n  \"overruns\": %llu,\n",
                 json_string(map_path).c_str(), json_string(map_id).c_str(), json_string(to_string(app.state())).c_str(),
                 static_cast<unsigned long long>(st.ticks), static_cast<unsigned long long>(es.counters.overruns));
    if (st.min_clearance < 1e8) std::fprintf(f, "  \"min_clearance_m\": %.6f,\n", st.min_clearance);
    else std::fprintf(f, "  \"min_clearance_m\": null,\n");
    std::fprintf(f, "  \"restricted_points\": %llu,\n  \"valve_interlock_ticks\": %llu,\n  \"valve_interlock_trips\": %llu,\n"
                 "  \"valve_open_near_restricted_ticks\": %llu,\n",
                 static_cast<unsigned long long>(restricted_count), static_cast<unsigned long long>(st.valve_interlock_ticks),
                 static_cast<unsigned long long>(st.valve_interlock_trips),
                 static_cast<unsigned long long>(st.valve_open_near_restricted_ticks));
    if (st.restricted_measured_ticks > 0 && st.min_restricted_distance < 1e8)
      std::fprintf(f, "  \"min_restricted_distance_m\": %.6f,\n", st.min_restricted_distance);
    else
      std::fprintf(f, "  \"min_restricted_distance_m\": null,\n");
    // Coverage of the map's blast surface (issue 20): null when there is none (no blast points, [coverage] off).
    if (coverage) {
      const CoverageReport cr = coverage->report();  // the runner has stopped: nothing steps it now
      std::fprintf(f, "  \"coverage_voxels\": %zu,\n  \"coverage_percent\": %.3f,\n  \"over_blast_percent\": %.3f,\n"
                   "  \"largest_unblasted_m2\": %.6f,\n  \"coverage_blast_s\": %.3f,\n",
                   cr.voxels, cr.coverage_percent(), cr.over_blast_percent(), cr.largest_unblasted_area(), coverage->blast_seconds());
    } else {
      std::fprintf(f, "  \"coverage_voxels\": 0,\n  \"coverage_percent\": null,\n  \"over_blast_percent\": null,\n"
                   "  \"largest_unblasted_m2\": null,\n  \"coverage_blast_s\": null,\n");
    }
    std::fprintf(f, "  \"intrusion_ticks\": %llu,\n  \"telemetry_csv\": %s,\n  \"telemetry_records\": %llu,\n  \"telemetry_lost\": %llu,\n",
                 static_cast<unsigned long long>(st.intrusion_ticks), json_string(csv).c_str(),
                 static_cast<unsigned long long>(ts.written - files->lost_rows()), static_cast<unsigned long long>(lost));
    std::fprintf(f, "  \"telemetry_last_segment\": %s,\n", json_string(last_segment).c_str());
    // This session's segments, oldest first (what `vf2hil plot SESSION_DIR` joins), and where they are.
    std::fprintf(f, "  \"telemetry_dir\": %s,\n  \"telemetry_segments\": [", json_string(tdir_root).c_str());
    bool first_seg = true;
    for (const auto& seg : files->segments()) {
      if (earlier_segments.count(seg.name) != 0) continue;
      std::fprintf(f, "%s%s", first_seg ? "" : ", ", json_string(seg.name).c_str());
      first_seg = false;
    }
    std::fprintf(f, "],\n");
    std::fprintf(f, "  \"device_problems\": [");
    for (std::size_t i = 0; i < problems_seen.size(); ++i)
      std::fprintf(f, "%s%s", i ? ", " : "", json_string(problems_seen[i]).c_str());
    std::fprintf(f, "]\n}\n");
    std::fclose(f);
    say("summary " + summary);
  } else {
    say("cannot write " + summary);
  }
  if (log != nullptr) std::fclose(log);
  return 0;
}

}  // namespace vf2::boards
