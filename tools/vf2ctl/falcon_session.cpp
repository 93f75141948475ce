#include "falcon_session.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "vf2/drivers/falcon/libftdi_link.hpp"
#include "vf2/hal/falcon_protocol.hpp"
#include "vf2/mocks/mock_falcon.hpp"
#include "vf2/tools/steady_ns.hpp"

namespace vf2ctl {

namespace fp = vf2::hal::falcon;
using vf2::hal::Nanoseconds;
using vf2::tools::Json;
using vf2::tools::rounded;
using vf2::tools::steady_ns;

std::atomic<bool> g_falcon_interrupted{false};

namespace {
extern "C" void on_interrupt(int) { g_falcon_interrupted.store(true); }

bool parse_double(const std::string& s, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(s, &used);
    return used == s.size() && std::isfinite(out);
  } catch (...) {
    return false;
  }
}

void sleep_until_ns(Nanoseconds t) {
  timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}
}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  (void)sigaction(SIGINT, &sa, nullptr);
  (void)sigaction(SIGTERM, &sa, nullptr);
}

std::string parse_device_spec(const std::string& text, DeviceSpec& out) {
  out = DeviceSpec{};
  if (text == "usb") return "";
  if (text.rfind("usb:", 0) == 0) {
    out.serial = text.substr(4);
    if (out.serial.empty()) return "--device usb: needs a serial number after the colon (or plain 'usb')";
    return "";
  }
  if (text != "mock" && text.rfind("mock:", 0) != 0)
    return "--device '" + text + "': expected usb, usb:SERIAL or mock[:OPTIONS]";
  out.kind = DeviceSpec::Kind::Mock;
  auto& m = out.mock;
  std::stringstream ss(text.size() > 5 ? text.substr(5) : "");
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    auto number = [&](double& v) { return eq != std::string::npos && parse_double(value, v); };
    const std::string bad = "--device mock: '" + item + "': ";
    if (key == "running" && eq == std::string::npos) m.firmware_running = true;
    else if (key == "image" && !value.empty()) m.image_path = value;
    else if (key == "serial" && !value.empty()) m.serial = value;
    else if (key == "x" || key == "y" || key == "z") {
      double v = 0;
      if (!number(v) || std::abs(v) > 60.0) return bad + "expected a position in mm (|v| <= 60)";
      m.grip_mm[key == "x" ? 0 : key == "y" ? 1 : 2] = v;
    } else if (key == "circle") {
      if (!number(m.circle_mm) || m.circle_mm < 0 || m.circle_mm > 40) return bad + "expected a radius in mm (0..40)";
    } else if (key == "home-at") {
      if (!number(m.home_at_s) || m.home_at_s < 0) return bad + "expected seconds >= 0";
    } else if (key == "unplug-at") {
      if (!number(m.unplug_at_s) || m.unplug_at_s < 0) return bad + "expected seconds >= 0";
    } else if (key == "press") {
      // BITS@T0-T1: button bits 1..15 held from T0 to T1 seconds after the device opened.
      const auto at = value.find('@');
      const auto dash = value.find('-', at == std::string::npos ? 0 : at);
      double bits = 0;
      MockFalconOptions::Press p;
      if (at == std::string::npos || dash == std::string::npos || !parse_double(value.substr(0, at), bits) ||
          !parse_double(value.substr(at + 1, dash - at - 1), p.from_s) || !parse_double(value.substr(dash + 1), p.to_s) ||
          bits < 1 || bits > 15 || bits != std::floor(bits) || p.to_s < p.from_s || p.from_s < 0)
        return bad + "expected press=BITS@T0-T1 (bits 1..15, seconds, T0 <= T1)";
      p.bits = static_cast<std::uint8_t>(bits);
      m.presses.push_back(p);
    } else {
      return bad + "unknown (running, image=PATH, serial=S, x=/y=/z=MM, circle=MM, press=BITS@T0-T1, home-at=S, unplug-at=S)";
    }
  }
  return "";
}

// The mock Falcon on the far end of an in-memory wire; the host side is FtdiMemoryLink (the sim board's
// transport). Every call into the link first advances the mock to the tool's clock, so the host-driven
// protocol runs as on USB: the driver's bytes reach the mock, its replies come back on the next read.
class MockFalconLink final : public vf2::hal::FtdiLink {
 public:
  MockFalconLink(const MockFalconOptions& o, std::vector<std::uint8_t> image)
      : opt_(o), mock_(wire_, make_config(o, std::move(image))), host_(wire_), t0_(steady_ns()) {
  }

  vf2::hal::LinkStatus open() override {
    pump();
    return host_.open();
  }
  void close() override { host_.close(); }
  [[nodiscard]] bool is_open() const override { return host_.is_open(); }
  vf2::hal::FtdiIoResult read(std::span<std::uint8_t> out) override {
    pump();
    return host_.read(out);
  }
  vf2::hal::FtdiIoResult write(std::span<const std::uint8_t> data) override {
    const auto r = host_.write(data);
    pump();
    return r;
  }
  vf2::hal::LinkStatus set_baud_rate(std::uint32_t baud) override { return after(host_.set_baud_rate(baud)); }
  vf2::hal::LinkStatus set_baud_divisor(std::uint16_t d) override { return after(host_.set_baud_divisor(d)); }
  vf2::hal::LinkStatus set_line_8n1() override { return after(host_.set_line_8n1()); }
  vf2::hal::LinkStatus set_flow_control_none() override { return after(host_.set_flow_control_none()); }
  vf2::hal::LinkStatus set_dtr(bool high) override { return after(host_.set_dtr(high)); }
  vf2::hal::LinkStatus set_rts(bool high) override { return after(host_.set_rts(high)); }
  vf2::hal::LinkStatus set_latency_timer(std::uint8_t ms) override { return after(host_.set_latency_timer(ms)); }
  vf2::hal::LinkStatus purge(vf2::hal::FtdiPurge which) override { return after(host_.purge(which)); }
  [[nodiscard]] const char* last_error() const override { return host_.last_error(); }

  [[nodiscard]] Json report() const {
    Json j;
    j["serial"] = opt_.serial;
    j["phase"] = phase_name(mock_.phase());
    j["uploads_completed"] = mock_.uploads_completed();
    j["image_bytes_received"] = mock_.image_bytes_received();
    j["host_packets"] = mock_.host_packets();
    j["bad_host_packets"] = mock_.bad_host_packets();
    const auto& m = mock_.motor_commands();
    j["last_motor_command"] = {m[0], m[1], m[2]};
    j["last_packet_zero_force"] = m[0] == 0 && m[1] == 0 && m[2] == 0;
    j["max_felt_force_n"] = {rounded(felt_max_[0], 3), rounded(felt_max_[1], 3), rounded(felt_max_[2], 3)};
    // The force of the last non-zero command where the grip was then (a resting grip: the steady state; during a
    // motion the driver's position lags the grip's by a packet, so the felt direction differs a little).
    j["last_felt_force_n"] = {rounded(last_felt_.x(), 3), rounded(last_felt_.y(), 3), rounded(last_felt_.z(), 3)};
    j["homed_mask"] = mock_.homed_mask();
    j["leds_seen"] = Json::array();
    for (const auto l : leds_seen_) j["leds_seen"].push_back(led_names(l));
    return j;
  }

  static std::string led_names(std::uint8_t l) {
    std::string s;
    if (l & fp::kLedRed) s += "red";
    if (l & fp::kLedGreen) s += s.empty() ? "green" : "+green";
    if (l & fp::kLedBlue) s += s.empty() ? "blue" : "+blue";
    return s.empty() ? "off" : s;
  }

 private:
  static vf2::mocks::MockFalconConfig make_config(const MockFalconOptions& o, std::vector<std::uint8_t> image) {
    vf2::mocks::MockFalconConfig c;
    c.firmware = std::move(image);
    c.firmware_running = o.firmware_running;
    c.grip_position_m = o.grip_mm * 1e-3;
    return c;
  }
  static const char* phase_name(vf2::mocks::MockFalcon::Phase p) {
    using P = vf2::mocks::MockFalcon::Phase;
    switch (p) {
      case P::Unplugged: return "unplugged";
      case P::Bootloader: return "bootloader";
      case P::Handshaken: return "handshaken";
      case P::Loading: return "loading";
      case P::Running: return "running";
      case P::Crashed: return "crashed";
    }
    return "?";
  }
  vf2::hal::LinkStatus after(vf2::hal::LinkStatus s) {
    pump();
    return s;
  }
  void pump() {
    const Nanoseconds now = steady_ns() - t0_;
    const double t = static_cast<double>(now) * 1e-9;
    if (opt_.unplug_at_s >= 0.0 && t >= opt_.unplug_at_s && mock_.phase() != vf2::mocks::MockFalcon::Phase::Unplugged)
      mock_.unplug();
    std::uint8_t bits = 0;
    for (const auto& p : opt_.presses)
      if (t >= p.from_s && t <= p.to_s) bits = static_cast<std::uint8_t>(bits | p.bits);
    mock_.set_buttons(bits);
    (void)mock_.set_grip_position(grip_at(t));
    mock_.step(now);
    const Vec3 f = mock_.cartesian_force();
    if (f.squaredNorm() > 0.0) last_felt_ = f;
    for (int i = 0; i < 3; ++i) felt_max_[static_cast<std::size_t>(i)] = std::max(felt_max_[static_cast<std::size_t>(i)], std::abs(f[i]));
    if (mock_.phase() == vf2::mocks::MockFalcon::Phase::Running && mock_.host_packets() > 0 &&
        (leds_seen_.empty() || leds_seen_.back() != mock_.leds()) && leds_seen_.size() < 256)
      leds_seen_.push_back(mock_.leds());
  }

  // The grip: where the options put it, on its circle, and the technician's homing motion — from home-at, pulled
  // straight out to (0, 0, 35) mm (past the index marks at z = 30 mm) in 0.2 s, held there until the firmware reports
  // every motor homed (the LED turns green), then pushed back in 0.2 s. Held rather than timed, so a stalled
  // process (a loaded machine) cannot miss the index marks.
  Vec3 grip_at(double t) {
    Vec3 p = opt_.grip_mm * 1e-3;
    if (opt_.circle_mm > 0.0) {
      p.x() += opt_.circle_mm * 1e-3 * std::cos(vf2::kPi * t);
      p.y() += opt_.circle_mm * 1e-3 * std::sin(vf2::kPi * t);
    }
    if (opt_.home_at_s < 0.0 || t < opt_.home_at_s) return p;
    const Vec3 out(0.0, 0.0, 0.035);
    if (home_back_at_ < 0.0) {
      if (mock_.homed_mask() == vf2::hal::falcon::kAllMotorsHomed && t >= opt_.home_at_s + 0.2) home_back_at_ = t;
      const double frac = std::min(1.0, (t - opt_.home_at_s) / 0.2);
      return (1.0 - frac) * p + frac * out;
    }
    const double frac = std::max(0.0, 1.0 - (t - home_back_at_) / 0.2);
    return (1.0 - frac) * p + frac * out;
  }

  MockFalconOptions opt_;
  double home_back_at_ = -1.0;
  Vec3 last_felt_ = Vec3::Zero();
  vf2::hal::FtdiWire wire_;
  vf2::mocks::MockFalcon mock_;
  vf2::hal::FtdiMemoryLink host_;
  Nanoseconds t0_;
  std::array<double, 3> felt_max_{0, 0, 0};
  std::vector<std::uint8_t> leds_seen_;
};

namespace {
std::vector<std::uint8_t> mock_image(const MockFalconOptions& o, const std::string& configured) {
  const std::string path = !o.image_path.empty() ? o.image_path : configured;
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!bytes.empty()) return bytes;
  }
  std::vector<std::uint8_t> pattern(1024);
  for (std::size_t i = 0; i < pattern.size(); ++i) pattern[i] = static_cast<std::uint8_t>((i * 37 + 11) & 0xFF);
  return pattern;
}
}  // namespace

FalconBackend::FalconBackend(const DeviceSpec& spec, vf2::config::FalconConfig cfg) : spec_(spec), cfg_(std::move(cfg)) {
  // The tool's 1 kHz thread is not a real-time thread: a scheduling delay of a few ms must not read as a lost
  // device (the daemon's 2 ms stands for its SCHED_FIFO loop). An unplug is still seen at once (USB error).
  cfg_.io.lost_timeout_s = std::max(cfg_.io.lost_timeout_s, kToolLostTimeoutS);
  if (spec.kind == DeviceSpec::Kind::Mock) {
    auto m = std::make_unique<MockFalconLink>(spec.mock, mock_image(spec.mock, cfg_.firmware_path));
    mock_ = m.get();
    link_ = std::move(m);
  } else {
    vf2::drivers::falcon::LibFtdiOptions o;
    o.serial_number = !spec.serial.empty() ? spec.serial : cfg_.serial_number;
    o.usb_read_timeout_ms = static_cast<int>(cfg_.io.usb_read_timeout_ms);
    link_ = std::make_unique<vf2::drivers::falcon::LibFtdiLink>(o);
  }
  device_ = std::make_unique<vf2::drivers::falcon::FalconDevice>(*link_, cfg_);
}

FalconBackend::~FalconBackend() = default;

std::string FalconBackend::name() const {
  if (spec_.kind == DeviceSpec::Kind::Mock) return "mock Falcon " + spec_.mock.serial;
  const std::string serial = !spec_.serial.empty() ? spec_.serial : cfg_.serial_number;
  return serial.empty() ? "Falcon (first found on USB)" : "Falcon " + serial;
}

Json FalconBackend::mock_report() const { return mock_ ? mock_->report() : Json(nullptr); }

Vec3 ForceLaw::force(const Vec3& p) const {
  Vec3 f = -spring_n_per_m * p;
  if (wall && p.z() < wall_z_m) f.z() += wall_n_per_m * (wall_z_m - p.z());
  return f;
}

std::string FalconPump::bring_up(const std::function<void(std::size_t, std::size_t)>& progress) {
  auto& dev = b_.device();
  Nanoseconds next_report = 0;
  while (true) {
    const Nanoseconds now = steady_ns();
    const auto r = dev.configure(now);
    if (r == vf2::hal::HapticResult::Ok) return "";
    if (r != vf2::hal::HapticResult::Pending) return dev.last_error();
    if (g_falcon_interrupted.load())
      return "interrupted while bringing the Falcon up (" + std::to_string(dev.loader().bytes_uploaded()) +
             " firmware bytes confirmed; the firmware is not running, so it drives no motor)";
    if (progress && now >= next_report) {
      progress(dev.loader().bytes_uploaded(), 0);
      next_report = now + 100'000'000;
    }
    // The loader never waits; give the chip (or the mock) a few hundred microseconds per step.
    ::usleep(200);
  }
}

void FalconPump::start(Mode mode, ForceLaw law, std::vector<std::uint8_t> led_steps, double led_step_s) {
  if (thread_.joinable()) return;
  mode_ = mode;
  law_ = law;
  led_steps_ = std::move(led_steps);
  led_step_s_ = led_step_s;
  stop_.store(false);
  ended_.store(false);
  stopped_ = false;
  if (mode == Mode::Force) (void)b_.device().activate(steady_ns());
  thread_ = std::thread([this] { run(); });
}

FalconSnapshot FalconPump::snapshot() const {
  FalconSnapshot s;
  (void)snap_.read(s);
  return s;
}

void FalconPump::run() {
  auto& dev = b_.device();
  const Nanoseconds t0 = steady_ns();
  Nanoseconds next = t0;
  FalconSnapshot s;
  vf2::hal::HapticSample sample;
  // The Falcon answers only what it receives: one idle packet first, so the first read has a reply to find
  // however long this thread took to start.
  if (dev.write(t0, vf2::hal::HapticCommand{}) != vf2::hal::HapticResult::Ok) {
    failure_ = dev.last_error();
    ended_.store(true, std::memory_order_release);
    return;
  }
  while (!stop_.load(std::memory_order_acquire)) {
    const Nanoseconds now = steady_ns();
    auto r = dev.read(now, sample);
    if (r != vf2::hal::HapticResult::Ok) {
      failure_ = dev.last_error();
      ended_.store(true, std::memory_order_release);
      return;
    }
    vf2::hal::HapticCommand cmd;
    if (mode_ == Mode::Force) {
      cmd.force_n = law_.force(sample.position_m);
      // The figure counts only what the driver will render: nothing before homing (it refuses).
      if (sample.homed || !b_.config().homing.required)
        for (int i = 0; i < 3; ++i)
        law_max_[static_cast<std::size_t>(i)] = std::max(law_max_[static_cast<std::size_t>(i)], std::abs(cmd.force_n[i]));
    }
    if (mode_ == Mode::Leds && !led_steps_.empty()) {
      // Raw runtime packets (zero force, the LEDs of this step): the driver lights only red/green itself.
      const auto step = static_cast<std::size_t>(static_cast<double>(now - t0) * 1e-9 / led_step_s_);
      fp::HostPacket p;
      p.leds = led_steps_[std::min(step, led_steps_.size() - 1)];
      const auto bytes = fp::encode(p);
      const auto w = b_.link().write(bytes);
      if (w.status != vf2::hal::LinkStatus::Ok) {
        failure_ = std::string("Falcon: USB write failed: ") + b_.link().last_error();
        ended_.store(true, std::memory_order_release);
        return;
      }
      s.leds = p.leds;
      s.motor[0] = s.motor[1] = s.motor[2] = 0;
    } else {
      r = dev.write(now, cmd);
      if (r != vf2::hal::HapticResult::Ok && r != vf2::hal::HapticResult::InvalidCommand) {
        failure_ = dev.last_error();
        ended_.store(true, std::memory_order_release);
        return;
      }
      const auto& sent = dev.last_sent();
      s.leds = sent.leds;
      for (std::size_t i = 0; i < 3; ++i) {
        s.motor[i] = sent.motor[i];
        max_motor_ = std::max(max_motor_, std::abs(static_cast<int>(sent.motor[i])));
      }
    }
    s.t_ns = now - t0;
    ++s.ticks;
    for (int i = 0; i < 3; ++i) {
      s.position_m[i] = sample.position_m[i];
      s.force_n[i] = cmd.force_n[i];
      s.encoders[i] = dev.encoders()[static_cast<std::size_t>(i)];
    }
    s.buttons = sample.buttons;
    s.homed = sample.homed;
    s.packets = sample.health.packets_received;
    s.bad_packets = sample.health.bad_packets;
    s.saturated = sample.health.saturated_writes;
    snap_.store(s);
    next += 1'000'000;
    if (next < steady_ns() - 5'000'000) next = steady_ns();  // fell behind (a loaded machine): do not burst
    sleep_until_ns(next);
  }
}

void FalconPump::stop() {
  if (stopped_) return;
  stopped_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  auto& dev = b_.device();
  const auto state = dev.state();
  if (state == vf2::hal::HapticState::Active || state == vf2::hal::HapticState::Inactive) {
    // The driver's idle packet: all three motor commands zero (Active → Inactive sends it; while Inactive
    // every write is one). Then Inactive → Unconfigured closes the link.
    const auto r = state == vf2::hal::HapticState::Active ? dev.deactivate(steady_ns())
                                                            : dev.write(steady_ns(), vf2::hal::HapticCommand{});
    const auto& m = dev.last_sent().motor;
    zero_sent_ = r == vf2::hal::HapticResult::Ok && m[0] == 0 && m[1] == 0 && m[2] == 0;
    zero_note_ = zero_sent_ ? "zero-force packet sent" : std::string("zero-force packet NOT sent: ") + dev.last_error();
    (void)dev.deactivate(steady_ns());
  } else {
    zero_sent_ = false;
    zero_note_ = std::string("zero-force packet could not be sent (the device is ") + vf2::hal::to_string(state) +
                 (failure_.empty() ? "" : ": " + failure_) + ")";
    (void)dev.deactivate(steady_ns());
  }
}

}  // namespace vf2ctl
