#pragma once
// The bridge_pc board: real backends from the configuration, the control task on a SCHED_FIFO thread.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "vf2/config/config.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/can_channel.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/hal/haptic_device.hpp"
#include "vf2/hal/robot_link.hpp"
#include "vf2/hal/safety_io.hpp"
#include "vf2/boards/device_keeper.hpp"
#include "vf2/boards/site_config.hpp"

namespace vf2::runtime {
class ViewPublisher;     // vf2/runtime/view_snapshot.hpp
class OperatorRequests;  // vf2/runtime/operator_requests.hpp
}

namespace vf2::boards {

// The drivers sit on kept transports (device_keeper.hpp): the real USB chip, serial port and CAN
// socket are opened and re-opened by the DeviceKeeper's thread, never by the control task.
class BridgePcBoard {
 public:
  // Builds the backends (closed); throws std::runtime_error naming the device and what failed.
  explicit BridgePcBoard(const config::Config& cfg);
  ~BridgePcBoard();
  [[nodiscard]] hal::HapticDevice& haptic() { return *haptic_; }
  [[nodiscard]] hal::RobotLink& robot() { return *robot_; }
  [[nodiscard]] hal::SafetyIo& safety() { return *safety_; }
  // What the DeviceKeeper looks after: the serial port, the CAN interface, the Falcon.
  [[nodiscard]] std::vector<KeptDevice*> kept_devices() { return {kept_serial_.get(), kept_can_.get(), kept_ftdi_.get()}; }

 private:
  std::unique_ptr<hal::FtdiLink> ftdi_;
  std::unique_ptr<KeptFtdiLink> kept_ftdi_;
  std::unique_ptr<hal::HapticDevice> haptic_;
  std::unique_ptr<hal::ByteStream> serial_;
  std::unique_ptr<KeptByteStream> kept_serial_;
  std::unique_ptr<hal::RobotLink> robot_;
  std::unique_ptr<hal::CanChannel> can_;
  std::unique_ptr<KeptCanChannel> kept_can_;
  std::unique_ptr<hal::SafetyIo> safety_;
};

// One configured device, opened once: what `vf2d --check` prints and what the daemon reports at start.
struct DeviceCheck {
  std::string device;  // e.g. "robot link /dev/ttyUSB0 (libserialport, 115200 baud)"
  bool ready = false;
  std::string why;     // what failed and why ("" when ready)
};
// Opens (and closes again) every device the configuration names: the DENSO serial port, the
// safety node's CAN interface, the Falcon's USB chip. No protocol traffic: a device that opens but
// does not answer is reported by the running daemon (robot link silent, heartbeat lost).
[[nodiscard]] std::vector<DeviceCheck> check_devices(const config::Config& cfg);
// "ready" or "FAILED: why", one line per device.
[[nodiscard]] std::string format_device_check(const DeviceCheck& d);

struct BridgePcOptions {
  SiteConfig site;           // the configuration to run (resolve_site_config)
  std::string map_path;      // vf2 map file ("" = the configuration's [map] file)
  std::string path_file;     // PathFollow path (vf2-path 1, config/paths/); "" = Teleop only
  std::string telemetry_dir; // "" = [telemetry] dir of the configuration, else /var/lib/vf2/telemetry
  bool check_only = false;   // --check: open every device once, print one line each, exit
  const std::atomic<bool>* stop_requested = nullptr;
  bool status_line = true;
  // The operator's view (vf2d --view-port / --record): the control task's snapshot, the map. nullptr = none.
  runtime::ViewPublisher* view = nullptr;
  // The operator's requests (vf2d: the viewer server's POST /api/request/<name>), handed to the control task
  // every 10 ms and logged. nullptr = none (nothing but the signals can ask the daemon for anything).
  runtime::OperatorRequests* requests = nullptr;
};

// Runs the site until a stop is requested (category 1 stop, then return). Returns the exit code:
// 0 stopped in order, 1 refused to start (configuration, map, devices for --check, control thread).
int run_bridge_pc(const BridgePcOptions& opt);

}  // namespace vf2::boards
