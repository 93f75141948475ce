// The device keeper (boards/bridge_pc/device_keeper.hpp): opening a device never runs on the real-time
// thread. The site's drivers (FalconDevice, DensoLink, SafetyIoNode) and the ControlApp run under the
// real-time runner on transports whose open() blocks 50 ms per attempt (a USB scan, a port that hangs):
// with the keeper no tick's own compute time (wake → end, the runner's histogram) comes near the period;
// the negative control — the same drivers on the same slow transports without the keeper, i.e. the
// retry inside the control task — has 50 ms ticks and overruns. A port that appears later is handed over
// and reported, a port lost is handed back and re-opened.
//
// Why the compute time and not "0 overruns": on a shared (virtual) build machine the SCHED_FIFO thread's
// wake-up latency alone reaches 1–3 ms now and then (measured: wake max 3.05 ms with the task's compute
// max 17–31 µs), so a run of 1.6 s may count a few overruns that no tick caused. The count is printed.
#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vf2/boards/device_keeper.hpp"
#include "vf2/config/config.hpp"
#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/rtos/executor.hpp"
#include "vf2/runtime/control_app.hpp"

using namespace vf2;
using boards::DeviceHandover;
using boards::DeviceKeeper;

namespace {

constexpr auto kOpenCost = std::chrono::milliseconds(50);

// A serial port that takes 50 ms to open, and opens only once `present`; `lose` makes the next read
// report a pulled cable. The bytes go into an in-memory pipe nobody answers (the robot stays silent).
class SlowPort final : public hal::ByteStream {
 public:
  hal::StreamError open() override {
    std::this_thread::sleep_for(kOpenCost);
    opens.fetch_add(1);
    if (!present.load()) {
      detail_ = "test: /dev/ttySLOW does not exist (yet)";
      return hal::StreamError::OpenFailed;
    }
    lose.store(false);
    detail_ = "";
    return pipe_.host().open();
  }
  void close() override { pipe_.host().close(); }
  [[nodiscard]] bool is_open() const override { return const_cast<hal::MemoryBytePipe&>(pipe_).host().is_open(); }
  hal::IoResult read(std::span<std::uint8_t> buf, hal::Nanoseconds timeout) override {
    if (lose.load()) return {0, hal::StreamError::Disconnected};
    return pipe_.host().read(buf, timeout);
  }
  hal::IoResult write(std::span<const std::uint8_t> data, hal::Nanoseconds timeout) override {
    return pipe_.host().write(data, timeout);
  }
  void discard_input() override { pipe_.host().discard_input(); }
  [[nodiscard]] std::string_view description() const override { return "/dev/ttySLOW"; }
  [[nodiscard]] std::string_view detail() const override { return detail_; }
  std::atomic<bool> present{false};
  std::atomic<bool> lose{false};
  std::atomic<int> opens{0};

 private:
  hal::MemoryBytePipe pipe_;
  std::string_view detail_;
};

// A Falcon that is never found, after a 50 ms USB scan.
class SlowAbsentFalcon final : public hal::FtdiLink {
 public:
  hal::LinkStatus open() override {
    std::this_thread::sleep_for(kOpenCost);
    return hal::LinkStatus::NotFound;
  }
  void close() override {}
  [[nodiscard]] bool is_open() const override { return false; }
  hal::FtdiIoResult read(std::span<std::uint8_t>) override { return {hal::LinkStatus::NotOpen, 0}; }
  hal::FtdiIoResult write(std::span<const std::uint8_t>) override { return {hal::LinkStatus::NotOpen, 0}; }
  hal::LinkStatus set_baud_rate(std::uint32_t) override { return hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_baud_divisor(std::uint16_t) override { return hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_line_8n1() override { return hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_flow_control_none() override { return hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_dtr(bool) override { return hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_rts(bool) override { return hal::LinkStatus::NotOpen; }
  hal::LinkStatus set_latency_timer(std::uint8_t) override { return hal::LinkStatus::NotOpen; }
  hal::LinkStatus purge(hal::FtdiPurge) override { return hal::LinkStatus::NotOpen; }
  [[nodiscard]] const char* last_error() const override { return "test: no Novint Falcon on the bus"; }
};

// A CAN interface that does not exist, after a 50 ms socket set-up.
class SlowAbsentCan final : public hal::CanChannel {
 public:
  hal::CanStatus open() override {
    std::this_thread::sleep_for(kOpenCost);
    return hal::CanStatus::NoSuchInterface;
  }
  void close() override {}
  [[nodiscard]] bool is_open() const override { return false; }
  hal::CanStatus send(const hal::CanFrame&) override { return hal::CanStatus::NotOpen; }
  hal::CanStatus receive(hal::CanFrame&, hal::Nanoseconds) override { return hal::CanStatus::NotOpen; }
  hal::CanStatus set_filters(std::span<const hal::CanFilter>) override { return hal::CanStatus::NotOpen; }
  hal::CanStatus set_error_mask(std::uint32_t) override { return hal::CanStatus::NotOpen; }
  [[nodiscard]] hal::CanBusState bus_state() const override { return hal::CanBusState::ErrorActive; }
  [[nodiscard]] const hal::CanChannelStats& stats() const override { return stats_; }
  [[nodiscard]] const char* last_error() const override { return "test: no network interface named \"can9\""; }

 private:
  hal::CanChannelStats stats_{};
};

struct Reports {
  std::mutex mu;
  std::vector<std::string> lines;
  void add(const std::string& l) {
    std::lock_guard<std::mutex> lk(mu);
    lines.push_back(l);
  }
  bool has(const std::string& l) {
    std::lock_guard<std::mutex> lk(mu);
    for (const auto& x : lines)
      if (x == l) return true;
    return false;
  }
};

// The site's composition: the drivers on (kept or raw) transports, the ControlApp as the real-time
// runner's task, exactly as run_bridge_pc wires them.
struct Site {
  explicit Site(bool with_keeper) {
    hal::ByteStream& serial = with_keeper ? static_cast<hal::ByteStream&>(kept_port) : port;
    hal::FtdiLink& usb = with_keeper ? static_cast<hal::FtdiLink&>(kept_falcon) : falcon_usb;
    hal::CanChannel& bus = with_keeper ? static_cast<hal::CanChannel&>(kept_can) : can;
    falcon = std::make_unique<drivers::falcon::FalconDevice>(usb, cfg.falcon);
    robot = std::make_unique<drivers::denso::DensoLink>(serial, cfg.robot_link);
    safety = std::make_unique<drivers::estop_can::SafetyIoNode>(bus, cfg.safety_io);
    if (with_keeper) {
      boards::DeviceKeeperOptions ko;
      ko.report = [this](const std::string& l) { reports.add(l); };
      keeper = std::make_unique<DeviceKeeper>(std::vector<boards::KeptDevice*>{&kept_port, &kept_can, &kept_falcon}, ko);
      keeper->start();
    }
    runtime::AppParams p;
    p.config_valid = true;
    app = std::make_unique<runtime::ControlApp>(p, *falcon, *robot, *safety, maps);
    rtos::RealtimeRunnerConfig rc;
    rc.warn_if_degraded = false;
    runner = std::make_unique<rtos::RealtimeRunner>(*app, rc);
  }
  ~Site() {
    runner->stop();
    if (keeper) keeper->stop();
  }
  config::Config cfg;
  SlowPort port;
  SlowAbsentFalcon falcon_usb;
  SlowAbsentCan can;
  boards::KeptByteStream kept_port{"robot link /dev/ttySLOW", port};
  boards::KeptFtdiLink kept_falcon{"Falcon", falcon_usb};
  boards::KeptCanChannel kept_can{"safety node on can9", can};
  Reports reports;
  std::unique_ptr<drivers::falcon::FalconDevice> falcon;
  std::unique_ptr<drivers::denso::DensoLink> robot;
  std::unique_ptr<drivers::estop_can::SafetyIoNode> safety;
  std::unique_ptr<DeviceKeeper> keeper;
  field::MapExchange maps;
  std::unique_ptr<runtime::ControlApp> app;
  std::unique_ptr<rtos::RealtimeRunner> runner;
};

bool wait_for(const std::function<bool()>& cond, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return cond();
}

}  // namespace

TEST_CASE("Device keeper: devices that take 50 ms to open cost the real-time loop no deadline, in the loop they do",
          "[site][devices][keeper][realtime]") {
  SECTION("with the keeper: no tick waits for a device while every device is retried") {
    Site s(true);
    (void)s.runner->start();
    std::this_thread::sleep_for(std::chrono::milliseconds(1600));
    s.runner->stop();
    const rtos::ExecutorStats st = s.runner->stats();
    INFO(s.runner->report().describe() << "; cycles " << st.counters.cycles << ", worst overrun " << st.counters.worst_overrun << " ns, wake p99 " << st.wake_latency.p99 << " max " << st.wake_latency.max << ", compute p99 " << st.compute.p99 << " max " << st.compute.max);
    CHECK(st.counters.cycles >= 1000);
    // The 50 ms opens ran elsewhere: no tick came near one (a VM's steal inside a tick could reach a few
    // ms, never an open's 50) — the criterion the negative control below fails — and all but the slowest
    // 1 % of ticks took under half a period. Not the slowest 0.1 %: of ~1,100 ticks that is the second-worst
    // tick, the machine's noise (CI, session 8: 1.4 ms while the VM stalled the loop's wake-ups by 12 ms).
    CHECK(st.compute.max < 40 * hal::kNsPerMs);
    CHECK(st.compute.p99 < hal::kNsPerMs / 2);
    WARN("with the keeper: " << st.counters.overruns << " overruns in " << st.counters.cycles
         << " cycles (wake-up latency max " << st.wake_latency.max << " ns, tick compute max " << st.compute.max << " ns)");
    s.keeper->stop();
    CHECK(s.keeper->attempts() >= 6);  // each device tried at start and again every 500 ms
    CHECK(s.reports.has("robot link /dev/ttySLOW: cannot open: test: /dev/ttySLOW does not exist (yet) (retrying every 500 ms)"));
    CHECK(s.reports.has("Falcon: cannot open: test: no Novint Falcon on the bus (retrying every 500 ms)"));
    CHECK(s.reports.has("safety node on can9: cannot open: no such CAN interface: test: no network interface named \"can9\" (retrying every 500 ms)"));
    // The control task saw them missing (its own codes, for the daemon's monitor) without waiting for any.
    CHECK(static_cast<hal::LinkResult>(s.app->devices().robot_open.load()) == hal::LinkResult::OpenFailed);
    CHECK(static_cast<hal::HapticResult>(s.app->devices().haptic_result.load()) == hal::HapticResult::DeviceNotFound);
  }
  SECTION("negative control: the same opens inside the control task overrun") {
    Site s(false);
    (void)s.runner->start();
    std::this_thread::sleep_for(std::chrono::milliseconds(1600));
    s.runner->stop();
    const rtos::ExecutorStats st = s.runner->stats();
    INFO("cycles " << st.counters.cycles << ", overruns " << st.counters.overruns);
    CHECK(st.compute.max >= 50 * hal::kNsPerMs);                    // a 50 ms open inside one tick
    CHECK(st.compute.p999 >= 50 * hal::kNsPerMs);                   // and more than 0.1 % of the ticks
    CHECK(st.counters.overruns >= 3);                               // three devices, each tried every 500 ms
    CHECK(st.counters.worst_overrun >= 40 * hal::kNsPerMs);
    CHECK(st.counters.skipped_releases >= 3 * 45);
  }
}

TEST_CASE("Device keeper: a port that appears later is handed to the control task, a lost one comes back and is re-opened",
          "[site][devices][keeper][realtime]") {
  Site s(true);
  (void)s.runner->start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(s.kept_port.handover().handovers() == 0);
  s.port.present.store(true);  // plugged in
  REQUIRE(wait_for([&] { return s.kept_port.handover().handovers() == 1; }, std::chrono::milliseconds(2000)));
  REQUIRE(wait_for([&] { return static_cast<hal::LinkResult>(s.app->devices().robot_open.load()) == hal::LinkResult::Ok; },
                   std::chrono::milliseconds(500)));
  CHECK(s.reports.has("robot link /dev/ttySLOW: opened, handed to the control task"));
  CHECK(s.kept_port.handover().owner() == DeviceHandover::Owner::Held);
  // Pulled: the driver sees the loss and closes the stream, which gives it back; the keeper re-opens it
  // (it is still there) and the driver's reconnect takes it again.
  const int opens_before = s.port.opens.load();
  s.port.lose.store(true);
  REQUIRE(wait_for([&] { return s.kept_port.handover().handovers() == 2; }, std::chrono::milliseconds(3000)));
  CHECK(s.port.opens.load() == opens_before + 1);
  CHECK(s.reports.has("robot link /dev/ttySLOW: given back by the control task (lost or restarted): reopening"));
  s.runner->stop();
  // Hand-over and hand-back cost the task nothing (the re-open ran on the keeper's thread): no tick near an
  // open, and the slowest 1 % under half a period (not 0.1 %: a few ticks of VM noise, as in the case above).
  CHECK(s.runner->stats().compute.max < 40 * hal::kNsPerMs);
  CHECK(s.runner->stats().compute.p99 < hal::kNsPerMs / 2);
}

TEST_CASE("Device handover: each side moves the owner word only in its own direction", "[site][devices][keeper]") {
  SlowPort port;
  port.present.store(true);
  boards::KeptByteStream kept("robot link /dev/ttySLOW", port);
  DeviceKeeper keeper({&kept}, {});
  // Nothing offered yet: the task's open fails at once, without touching the port.
  CHECK(kept.open() == hal::StreamError::OpenFailed);
  CHECK(std::string(kept.detail()) == "not opened yet: the device keeper (re)opens it, see the daemon's device lines");
  CHECK(port.opens.load() == 0);
  std::array<std::uint8_t, 4> buf{};
  CHECK(kept.read(buf, 0).error == hal::StreamError::NotOpen);
  keeper.service(0);
  CHECK(port.opens.load() == 1);
  CHECK(kept.handover().owner() == DeviceHandover::Owner::Offered);
  keeper.service(1);  // offered and not taken: the keeper leaves it alone
  CHECK(port.opens.load() == 1);
  CHECK(kept.open() == hal::StreamError::Ok);
  CHECK(kept.is_open());
  CHECK(kept.handover().owner() == DeviceHandover::Owner::Held);
  CHECK(kept.read(buf, 0).error == hal::StreamError::Ok);
  kept.close();
  CHECK_FALSE(kept.is_open());
  CHECK(kept.handover().owner() == DeviceHandover::Owner::Returned);
  CHECK(port.is_open());                 // still open: only the keeper closes the real port
  keeper.service(2);                     // closes it, then opens it again at once
  CHECK(port.opens.load() == 2);
  CHECK(kept.handover().owner() == DeviceHandover::Owner::Offered);
  keeper.stop();
  CHECK_FALSE(port.is_open());
  CHECK(kept.handover().owner() == DeviceHandover::Owner::Keeper);
}
