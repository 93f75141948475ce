#include "vf2/boards/bridge_pc.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "vf2/board/content_hash.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/config/path_file.hpp"
#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/drivers/estop_can/socketcan_channel.hpp"
#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/drivers/falcon/libftdi_link.hpp"
#include "vf2/drivers/serial/serial_factory.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/runtime/control_app.hpp"

namespace vf2::boards {

BridgePcBoard::BridgePcBoard(const config::Config& cfg) {
  drivers::falcon::LibFtdiOptions fo;
  fo.serial_number = cfg.falcon.serial_number;
  fo.usb_read_timeout_ms = static_cast<int>(cfg.falcon.io.usb_read_timeout_ms);
  ftdi_ = std::make_unique<drivers::falcon::LibFtdiLink>(fo);
  haptic_ = std::make_unique<drivers::falcon::FalconDevice>(*ftdi_, cfg.falcon);
  serial_ = drivers::serial::make_serial_stream(cfg.robot_link.port, cfg.robot_link.baud, cfg.robot_link.backend);
  if (!serial_) throw std::runtime_error("robot_link: no serial backend for port '" + cfg.robot_link.port + "'");
  robot_ = std::make_unique<drivers::denso::DensoLink>(*serial_, cfg.robot_link);
  can_ = std::make_unique<drivers::estop_can::SocketCanChannel>(cfg.safety_io.interface);
  safety_ = std::make_unique<drivers::estop_can::SafetyIoNode>(*can_, cfg.safety_io);
}

BridgePcBoard::~BridgePcBoard() = default;

int run_bridge_pc(const BridgePcOptions& opt) {
  const config::LoadResult loaded = config::load_config(opt.config_text, opt.config_name);
  std::fputs(loaded.diagnostics.to_string().c_str(), stderr);
  if (!loaded.ok()) {
    std::fprintf(stderr, "vf2d: %s is invalid: refusing to arm\n", opt.config_name.c_str());
    return 1;
  }
  const std::string map_path = !opt.map_path.empty() ? opt.map_path : loaded.config.map_file.file;
  if (map_path.empty()) {
    std::fprintf(stderr, "vf2d: no map ([map] file or --map FILE): without the structure's point cloud the robot must not move\n");
    return 1;
  }
  field::MapExchange maps;
  try {
    const board::MapFile mf = board::read_map_file(map_path);
    // The configuration pins its map: a different map (another scan, a corrupted copy) is refused.
    const std::string pinned = loaded.config.map_file.hash;
    const std::string actual = "blake2b-256:" + board::to_hex(mf.hash);
    if (!pinned.empty() && pinned != actual)
      throw std::runtime_error("hash " + actual + " differs from the configuration's [map] hash " + pinned);
    field::MapConfig mc;
    mc.max_points = mf.points.size() + 16;
    auto map = std::make_unique<field::OccupancyMap>(mc);
    const field::LoadReport rep = map->load(mf.points);
    if (rep.status != Status::Ok) throw std::runtime_error(rep.message);
    std::unique_ptr<field::OccupancyMap> first = std::move(map);
    (void)maps.publish(first);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vf2d: map %s: %s: refusing to arm\n", map_path.c_str(), e.what());
    return 1;
  }
  std::unique_ptr<BridgePcBoard> board;
  try {
    board = std::make_unique<BridgePcBoard>(loaded.config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vf2d: %s\n", e.what());
    return 1;
  }
  const runtime::AppParams params = runtime::app_params_from(loaded.config);
  runtime::ControlApp app(params, board->haptic(), board->robot(), board->safety(), maps, nullptr);
  if (!opt.path_file.empty()) {
    std::ifstream in(opt.path_file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    config::Diagnostics diag;
    const auto path = in ? config::parse_path_file(text.str(), opt.path_file, diag) : std::nullopt;
    if (!in) std::fprintf(stderr, "vf2d: cannot read the path file %s\n", opt.path_file.c_str());
    std::fputs(diag.to_string().c_str(), stderr);
    if (!path || app.load_path(path->waypoints.data(), path->waypoints.size()) != Status::Ok) {
      std::fprintf(stderr, "vf2d: path %s refused: PathFollow is not available\n", opt.path_file.c_str());
      return 1;
    }
  }
  rtos::RealtimeRunnerConfig rc;
  rc.schedule.period = static_cast<hal::Nanoseconds>(params.dt * 1e9);
  rtos::RealtimeRunner runner(app, rc);
  (void)runner.start();
  bool stopping = false;
  while (true) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    app.set_overruns(runner.stats().counters.overruns);
    if (!stopping && opt.stop_requested != nullptr && opt.stop_requested->load()) {
      app.request(runtime::Request::Stop);
      stopping = true;
    }
    const SafetyState s = app.state();
    if (opt.status_line) {
      const auto st = runner.stats();
      std::fprintf(stderr, "\r%-12s overruns %llu  wake p99 %.1f us  step p99 %.1f us  min clearance %.1f mm   ",
                   to_string(s), static_cast<unsigned long long>(st.counters.overruns),
                   static_cast<double>(st.wake_latency.p99) * 1e-3, static_cast<double>(st.compute.p99) * 1e-3,
                   app.stats().min_clearance < 1e8 ? app.stats().min_clearance * 1e3 : 0.0);
    }
    if (stopping && (s == SafetyState::EStopLatched || s == SafetyState::Fault || s == SafetyState::Boot ||
                     s == SafetyState::Configured))
      break;
  }
  runner.stop();
  std::fprintf(stderr, "\nvf2d: stopped in %s\n", to_string(app.state()));
  return 0;
}

}  // namespace vf2::boards
