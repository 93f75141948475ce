#pragma once
// The Falcon for vf2ctl's commissioning commands (`vf2ctl falcon …` and the Falcon dead-man of `vf2ctl robot
// jog`): which device (`--device`), the real driver on it (drivers/falcon FalconDevice over an FtdiLink), and a
// 1 kHz service thread that keeps the host-driven Falcon talking while the command does something else.
//
// --device:
//   usb            the first Falcon libftdi1 finds (VID 0403, PID CB48; or [falcon] serial_number)
//   usb:SERIAL     the Falcon with that USB serial number
//   mock[:OPTS]    MockFalcon (hal/mocks) in this process, on the device end of an in-memory FtdiWire; the
//                  driver talks to it through FtdiMemoryLink — the transport the sim board uses — so every byte
//                  of the bootloader and runtime protocols crosses the same FtdiLink interface as on USB. The
//                  mock is stepped at the tool's monotonic clock on every read and write of the link.
//                  OPTS, comma-separated: running | image=PATH | serial=S | x=MM | y=MM | z=MM | circle=MM |
//                  press=BITS@T0-T1 (repeatable) | home-at=S | unplug-at=S
// Blocking and allocating: a commissioning tool, not the real-time path.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "vf2/config/falcon_config.hpp"
#include "vf2/core/types.hpp"
#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/rtos/seqlock.hpp"
#include "vf2/tools/json_out.hpp"

namespace vf2ctl {

using vf2::Vec3;

// Set by SIGINT/SIGTERM while a Falcon command (or a jog) runs: every loop checks it and ends with zero force.
extern std::atomic<bool> g_falcon_interrupted;
void install_interrupt_handler();

struct MockFalconOptions {
  bool firmware_running = false;
  std::string image_path;  // the image the mock's bootloader accepts ("" = the one vf2ctl loads, else 1 KiB of pattern)
  std::string serial = "MOCK0001";
  Vec3 grip_mm = Vec3::Zero();
  double circle_mm = 0.0;  // the grip circles in the x–y plane at 0.5 Hz
  struct Press {
    std::uint8_t bits = 0;
    double from_s = 0.0, to_s = 0.0;
  };
  std::vector<Press> presses;
  double home_at_s = -1.0;    // the technician pulls the grip out to the index marks (and back) at this time
  double unplug_at_s = -1.0;  // the cable is pulled
};

struct DeviceSpec {
  enum class Kind { Usb, Mock } kind = Kind::Usb;
  std::string serial;  // usb:SERIAL
  MockFalconOptions mock;
};
// "" on success, else what is wrong with the text (a usage error).
[[nodiscard]] std::string parse_device_spec(const std::string& text, DeviceSpec& out);

class MockFalconLink;

// The lost-device timeout of the tool's service thread (the largest [falcon.io] lost_timeout_ms allows).
inline constexpr double kToolLostTimeoutS = 0.100;

// One opened device: the link (USB or mock) and the driver on it.
class FalconBackend {
 public:
  FalconBackend(const DeviceSpec& spec, vf2::config::FalconConfig cfg);
  ~FalconBackend();
  FalconBackend(const FalconBackend&) = delete;
  FalconBackend& operator=(const FalconBackend&) = delete;

  [[nodiscard]] vf2::hal::FtdiLink& link() { return *link_; }
  [[nodiscard]] vf2::drivers::falcon::FalconDevice& device() { return *device_; }
  [[nodiscard]] const vf2::config::FalconConfig& config() const { return cfg_; }
  [[nodiscard]] bool is_mock() const { return mock_ != nullptr; }
  [[nodiscard]] std::string name() const;
  // What the mock device saw on its end of the wire (null for USB): packets, the last motor command, the force
  // its grip felt, the LED states in order, the homed mask.
  [[nodiscard]] vf2::tools::Json mock_report() const;

 private:
  DeviceSpec spec_;
  vf2::config::FalconConfig cfg_;
  std::unique_ptr<vf2::hal::FtdiLink> link_;
  MockFalconLink* mock_ = nullptr;  // link_ when it is the mock
  std::unique_ptr<vf2::drivers::falcon::FalconDevice> device_;
};

// What the service thread publishes each tick (a seqlock: the thread never waits for a reader).
struct FalconSnapshot {
  std::int64_t t_ns = 0;  // since the pump started
  std::uint64_t ticks = 0;
  double position_m[3] = {0, 0, 0};
  double force_n[3] = {0, 0, 0};  // the force law's request this tick (before the driver's clamp)
  std::int16_t encoders[3] = {0, 0, 0};
  std::int16_t motor[3] = {0, 0, 0};  // the motor command the driver sent (firmware units)
  std::uint32_t buttons = 0;
  bool homed = false;
  std::uint8_t leds = 0;
  std::uint64_t packets = 0, bad_packets = 0, saturated = 0;
};

// The force a technician can feel: a spring to the centre of the workspace and a wall (a plane normal to z).
struct ForceLaw {
  double spring_n_per_m = 0.0;
  bool wall = false;
  double wall_z_m = -0.020;      // the wall's plane; the grip is pushed back when z < wall_z_m
  double wall_n_per_m = 0.0;
  [[nodiscard]] Vec3 force(const Vec3& p) const;
};

class FalconPump {
 public:
  enum class Mode { Idle, Force, Leds };
  explicit FalconPump(FalconBackend& backend) : b_(backend) {}
  ~FalconPump() { stop(); }
  FalconPump(const FalconPump&) = delete;
  FalconPump& operator=(const FalconPump&) = delete;

  // Brings the device up on the calling thread (the firmware loader: probe, and the upload when it is not
  // running). `progress` is called about every 100 ms with the bytes uploaded. "" on success, else why.
  // Stops early (with a message) on an interrupt.
  std::string bring_up(const std::function<void(std::size_t uploaded, std::size_t total)>& progress = {});
  [[nodiscard]] bool firmware_uploaded() const { return b_.device().firmware_uploaded(); }

  // Starts the 1 kHz thread. Force: activates the device (forces only once homed, the driver decides).
  // Leds: the LEDs follow `led_steps` (each for `led_step_s`), zero force, raw runtime packets.
  void start(Mode mode, ForceLaw law = {}, std::vector<std::uint8_t> led_steps = {}, double led_step_s = 1.0);
  // Stops the thread and sends zero force (the driver's deactivate: its idle packet). Idempotent.
  void stop();
  [[nodiscard]] bool running() const { return thread_.joinable() && !ended_.load(std::memory_order_acquire); }
  // The thread ended by itself (the device was lost or failed): why.
  [[nodiscard]] bool failed() const { return ended_.load(std::memory_order_acquire); }
  [[nodiscard]] const std::string& failure() const { return failure_; }  // after failed() or stop()
  [[nodiscard]] FalconSnapshot snapshot() const;
  // After stop(): whether the zero-force packet went out, and if not, why.
  [[nodiscard]] bool zero_force_sent() const { return zero_sent_; }
  [[nodiscard]] const std::string& zero_force_note() const { return zero_note_; }
  [[nodiscard]] double law_max_abs_n(int axis) const { return law_max_[static_cast<std::size_t>(axis)]; }
  [[nodiscard]] int max_abs_motor() const { return max_motor_; }

 private:
  void run();
  FalconBackend& b_;
  Mode mode_ = Mode::Idle;
  ForceLaw law_;
  std::vector<std::uint8_t> led_steps_;
  double led_step_s_ = 1.0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ended_{false};
  std::string failure_;  // written by the thread before ended_ (release), read after (acquire) or after join
  vf2::rtos::Seqlock<FalconSnapshot> snap_;
  std::array<double, 3> law_max_{0, 0, 0};  // thread-owned; read after join
  int max_motor_ = 0;
  bool stopped_ = false;
  bool zero_sent_ = false;
  std::string zero_note_;
};

}  // namespace vf2ctl
