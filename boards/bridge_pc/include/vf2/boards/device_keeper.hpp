#pragma once
// The device keeper: opening a device (the Falcon's USB scan, the serial port, the CAN socket) is a
// system call that may take tens of milliseconds — far longer than the 1 ms control period — so it
// never runs on the real-time thread. A non-real-time keeper thread owns every closed transport, opens
// it (retrying every `retry` while it fails), and hands the opened transport to the control task; a
// transport the task closes (the driver saw it lost, or restarts it) comes back to the keeper, which
// closes it for real and opens it again.
//
// The hand-over is one atomic owner word per device (DeviceHandover), each transition made by one side
// only, with release/acquire ordering: the keeper touches the real transport only while it owns it,
// the task only while it holds it. The task's side is a plain load or store: no lock, no allocation,
// no system call. The drivers see a normal hal transport (KeptByteStream, KeptFtdiLink,
// KeptCanChannel) whose open() succeeds only once the keeper has offered an opened device.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/can_channel.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/hal/ftdi_link.hpp"

namespace vf2::boards {

class DeviceHandover {
 public:
  enum class Owner : std::uint8_t {
    Keeper,    // closed; the keeper opens it                         (keeper → Offered)
    Offered,   // opened by the keeper, not yet taken by the task    (task → Held)
    Held,      // the task uses it                                    (task → Returned)
    Returned,  // given back by the task; the keeper closes it        (keeper → Keeper)
  };
  [[nodiscard]] Owner owner() const { return owner_.load(std::memory_order_acquire); }

  // --- the task's side (real-time thread): one atomic load or store each ---
  // Offered → Held: true when the task now holds the opened transport.
  [[nodiscard]] bool take() {
    if (owner_.load(std::memory_order_acquire) != Owner::Offered) return false;
    owner_.store(Owner::Held, std::memory_order_relaxed);  // only the task leaves Offered
    taken_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  // Held → Returned (the task stops using the transport before this store).
  void give_back() { owner_.store(Owner::Returned, std::memory_order_release); }

  // --- the keeper's side ---
  void offer() { owner_.store(Owner::Offered, std::memory_order_release); }
  void reclaim() { owner_.store(Owner::Keeper, std::memory_order_relaxed); }

  // How many times the task took an opened device.
  [[nodiscard]] std::uint64_t handovers() const { return taken_.load(std::memory_order_relaxed); }

 private:
  std::atomic<Owner> owner_{Owner::Keeper};
  std::atomic<std::uint64_t> taken_{0};
};

// One device the keeper looks after: the real transport behind a handover.
class KeptDevice {
 public:
  virtual ~KeptDevice() = default;
  // e.g. "robot link /dev/ttyUSB0": how the keeper's reports name it.
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] DeviceHandover& handover() { return handover_; }
  // Keeper thread only, while the keeper owns the transport: open it (false + why when it fails),
  // close it.
  virtual bool open_real(std::string& why) = 0;
  virtual void close_real() = 0;

 protected:
  explicit KeptDevice(std::string name) : name_(std::move(name)) {}
  // What the task-side transport says while it has no device (stable storage, never changes).
  static constexpr const char* kNotHandedOver = "not opened yet: the device keeper (re)opens it, see the daemon's device lines";
  DeviceHandover handover_;

 private:
  std::string name_;
};

// The serial port of the robot link.
class KeptByteStream final : public hal::ByteStream, public KeptDevice {
 public:
  KeptByteStream(std::string name, hal::ByteStream& real) : KeptDevice(std::move(name)), real_(real) {}
  hal::StreamError open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return held_; }
  hal::IoResult read(std::span<std::uint8_t> buf, hal::Nanoseconds timeout) override;
  hal::IoResult write(std::span<const std::uint8_t> data, hal::Nanoseconds timeout) override;
  void discard_input() override;
  [[nodiscard]] std::string_view description() const override { return real_.description(); }
  [[nodiscard]] std::string_view detail() const override { return held_ ? real_.detail() : kNotHandedOver; }
  bool open_real(std::string& why) override;
  void close_real() override { real_.close(); }

 private:
  hal::ByteStream& real_;
  bool held_ = false;  // task side only
};

// The Falcon's USB chip.
class KeptFtdiLink final : public hal::FtdiLink, public KeptDevice {
 public:
  KeptFtdiLink(std::string name, hal::FtdiLink& real) : KeptDevice(std::move(name)), real_(real) {}
  hal::LinkStatus open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return held_; }
  hal::FtdiIoResult read(std::span<std::uint8_t> out) override;
  hal::FtdiIoResult write(std::span<const std::uint8_t> data) override;
  hal::LinkStatus set_baud_rate(std::uint32_t baud) override { return held_ ? real_.set_baud_rate(baud) : hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_baud_divisor(std::uint16_t d) override { return held_ ? real_.set_baud_divisor(d) : hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_line_8n1() override { return held_ ? real_.set_line_8n1() : hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_flow_control_none() override { return held_ ? real_.set_flow_control_none() : hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_dtr(bool high) override { return held_ ? real_.set_dtr(high) : hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_rts(bool high) override { return held_ ? real_.set_rts(high) : hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_latency_timer(std::uint8_t ms) override { return held_ ? real_.set_latency_timer(ms) : hal::LinkStatus::NotOpen; }
  hal::LinkStatus purge(hal::FtdiPurge which) override { return held_ ? real_.purge(which) : hal::LinkStatus::NotOpen; }
  [[nodiscard]] const char* last_error() const override { return held_ ? real_.last_error() : kNotHandedOver; }
  bool open_real(std::string& why) override;
  void close_real() override { real_.close(); }

 private:
  hal::FtdiLink& real_;
  bool held_ = false;
};

// The safety node's CAN interface.
class KeptCanChannel final : public hal::CanChannel, public KeptDevice {
 public:
  KeptCanChannel(std::string name, hal::CanChannel& real) : KeptDevice(std::move(name)), real_(real) {}
  hal::CanStatus open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return held_; }
  hal::CanStatus send(const hal::CanFrame& frame) override { return held_ ? real_.send(frame) : hal::CanStatus::NotOpen; }
  hal::CanStatus receive(hal::CanFrame& out, hal::Nanoseconds timeout) override;
  hal::CanStatus set_filters(std::span<const hal::CanFilter> filters) override {
    return held_ ? real_.set_filters(filters) : hal::CanStatus::NotOpen;
  }
  hal::CanStatus set_error_mask(std::uint32_t classes) override {
    return held_ ? real_.set_error_mask(classes) : hal::CanStatus::NotOpen;
  }
  [[nodiscard]] hal::CanBusState bus_state() const override { return held_ ? real_.bus_state() : hal::CanBusState::ErrorActive; }
  [[nodiscard]] const hal::CanChannelStats& stats() const override { return held_ ? real_.stats() : idle_stats_; }
  [[nodiscard]] const char* last_error() const override { return held_ ? real_.last_error() : kNotHandedOver; }
  bool open_real(std::string& why) override;
  void close_real() override { real_.close(); }

 private:
  hal::CanChannel& real_;
  bool held_ = false;
  hal::CanChannelStats idle_stats_{};
};

struct DeviceKeeperOptions {
  hal::Nanoseconds retry = 500 * hal::kNsPerMs;  // a device that failed to open is tried again after this long
  hal::Nanoseconds poll = 5 * hal::kNsPerMs;     // how often the keeper looks for devices given back
  // Called on the keeper's thread on every change of a device's condition, e.g.
  // "robot link /dev/ttyUSB0: cannot open: ... (retrying every 500 ms)" or "...: opened, handed to the control task".
  std::function<void(const std::string&)> report;
};

class DeviceKeeper {
 public:
  DeviceKeeper(std::vector<KeptDevice*> devices, DeviceKeeperOptions options);
  ~DeviceKeeper();  // stop()
  DeviceKeeper(const DeviceKeeper&) = delete;
  DeviceKeeper& operator=(const DeviceKeeper&) = delete;

  // Starts the keeper thread (the first open attempts happen at once).
  void start();
  // Stops the thread and closes every transport. Call it only once the control task no longer runs.
  void stop();
  // One pass of the keeper at `now` (its thread calls this; tests may call it directly instead of start()).
  void service(hal::Nanoseconds now);
  // open_real attempts made so far (keeper thread; read after stop()/between service() calls).
  [[nodiscard]] std::uint64_t attempts() const { return attempts_.load(std::memory_order_relaxed); }

 private:
  struct Slot {
    KeptDevice* device = nullptr;
    hal::Nanoseconds next_attempt = 0;
    std::string last_report;
  };
  void say(Slot& s, const std::string& what);
  std::vector<Slot> slots_;
  DeviceKeeperOptions opt_;
  std::atomic<std::uint64_t> attempts_{0};
  std::mutex mu_;  // only between the keeper thread and stop() (neither is real time)
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace vf2::boards
