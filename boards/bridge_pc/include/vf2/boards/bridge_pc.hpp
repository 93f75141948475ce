#pragma once
// The bridge_pc board: real backends from the configuration, the control task on a SCHED_FIFO thread.
#include <atomic>
#include <memory>
#include <string>

#include "vf2/config/config.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/can_channel.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/hal/haptic_device.hpp"
#include "vf2/hal/robot_link.hpp"
#include "vf2/hal/safety_io.hpp"

namespace vf2::boards {

class BridgePcBoard {
 public:
  // Builds the backends; throws std::runtime_error naming the device and what failed.
  explicit BridgePcBoard(const config::Config& cfg);
  ~BridgePcBoard();
  [[nodiscard]] hal::HapticDevice& haptic() { return *haptic_; }
  [[nodiscard]] hal::RobotLink& robot() { return *robot_; }
  [[nodiscard]] hal::SafetyIo& safety() { return *safety_; }

 private:
  std::unique_ptr<hal::FtdiLink> ftdi_;
  std::unique_ptr<hal::HapticDevice> haptic_;
  std::unique_ptr<hal::ByteStream> serial_;
  std::unique_ptr<hal::RobotLink> robot_;
  std::unique_ptr<hal::CanChannel> can_;
  std::unique_ptr<hal::SafetyIo> safety_;
};

struct BridgePcOptions {
  std::string config_text;   // the configuration to run (from --config or the flash store)
  std::string config_name;   // for messages
  std::string map_path;      // vf2 map file ("" = no map: the controller refuses to arm)
  std::string path_file;     // PathFollow path (vf2-path 1, config/paths/); "" = Teleop only
  const std::atomic<bool>* stop_requested = nullptr;
  bool status_line = true;
};

// Runs the site until a stop is requested (category 1 stop, then return). Returns the exit code.
int run_bridge_pc(const BridgePcOptions& opt);

}  // namespace vf2::boards
