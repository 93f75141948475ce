// vf2ctl falcon [--device usb|usb:SERIAL|mock:…] [--config F] [--firmware FILE] [--json] …: the haptic device
// alone, before the daemon runs (falcon_session.hpp: the device, the driver, the 1 kHz service thread).
//   list        the Falcons on USB: serial, description, firmware running or not
//   firmware    load the firmware (progress on stderr); "already running" when it runs
//   home        wait until the technician has pulled the grip out and pushed it in (all motors homed)
//   live        position / buttons / encoder counts, live
//   led         red, green, blue, all, off — each for --step-s
//   buttons     press each grip button once: which were seen pressed and released
//   force       a spring to the centre and a wall the technician can feel, within [falcon.force]'s limits
// Every command that talks to a running firmware ends with the driver's zero-force packet — at its end, on
// Ctrl-C (SIGINT/SIGTERM) and on an error — and says whether it went out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "config_file.hpp"
#include "falcon_session.hpp"
#include "vf2/drivers/falcon/libftdi_link.hpp"
#include "vf2/hal/falcon_protocol.hpp"
#include "vf2/tools/json_out.hpp"
#include "vf2/tools/steady_ns.hpp"

namespace vf2ctl {
namespace {

namespace fp = vf2::hal::falcon;
using vf2::tools::Json;
using vf2::tools::rounded;
using vf2::tools::steady_ns;
constexpr double kKgf = 9.80665;

struct Options {
  std::string device = "usb";
  std::string config;
  std::string firmware;
  bool json = false;
  double seconds = -1.0;  // per command default when < 0
  double rate_hz = 10.0;
  double step_s = 1.0;
  int expect_mask = 0x0F;
  double timeout_s = 60.0;
  double spring_n_per_mm = 0.1;
  double wall_z_mm = -20.0;
  double wall_n_per_mm = 1.0;
  bool no_wall = false;
};

struct Opened {
  DeviceSpec spec;
  std::unique_ptr<FalconBackend> backend;
};

// The configuration's [falcon] with --firmware applied, and the device. Exit code on failure.
int open_device(const Options& opt, Opened& out) {
  if (const std::string err = parse_device_spec(opt.device, out.spec); !err.empty()) {
    std::fprintf(stderr, "vf2ctl falcon: %s\n", err.c_str());
    return kExitUsage;
  }
  const auto cfg = load_config_file(opt.config);
  if (!cfg) return kExitFailed;
  auto falcon = cfg->falcon;
  if (!opt.firmware.empty()) falcon.firmware_path = opt.firmware;
  out.backend = std::make_unique<FalconBackend>(out.spec, falcon);
  return kExitOk;
}

std::string mm3(const double p[3]) {
  char b[96];
  std::snprintf(b, sizeof b, "(%+8.3f, %+8.3f, %+8.3f) mm", p[0] * 1e3, p[1] * 1e3, p[2] * 1e3);
  return b;
}

std::string button_text(std::uint32_t b) {
  std::string s;
  for (int i = 0; i < 4; ++i)
    if (b & (1U << i)) s += (s.empty() ? "" : "+") + std::to_string(i + 1);
  return s.empty() ? "none" : s;
}

Json position_json(const double p[3]) { return {rounded(p[0] * 1e3, 3), rounded(p[1] * 1e3, 3), rounded(p[2] * 1e3, 3)}; }

// The end of every command that brought the device up: zero force, what the technician should know.
void finish(FalconPump& pump, FalconBackend& b, Json& doc, bool json) {
  pump.stop();
  doc["zero_force_sent"] = pump.zero_force_sent();
  if (b.is_mock()) doc["mock"] = b.mock_report();
  if (json) std::puts(vf2::tools::json_text(doc).c_str());
  else std::printf("%s\n", pump.zero_force_note().c_str());
}

// Brings the device up (loading the firmware when needed), with the failure named. Exit code.
int bring_up(const Options& opt, FalconBackend& b, FalconPump& pump, Json& doc, const char* cmd) {
  doc["device"] = b.name();
  const std::string err = pump.bring_up();
  if (!err.empty()) {
    doc["ok"] = false;
    doc["error"] = err;
    std::fprintf(stderr, "vf2ctl falcon %s: %s\n", cmd, err.c_str());
    finish(pump, b, doc, opt.json);
    return kExitFailed;
  }
  if (!opt.json)
    std::printf("%s: firmware %s\n", b.name().c_str(), pump.firmware_uploaded() ? "loaded" : "running");
  return kExitOk;
}

// Waits while the pump runs; false when it failed (the reason in pump.failure()).
bool wait_running(FalconPump& pump, double seconds) {
  const auto end = steady_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (steady_ns() < end && !g_falcon_interrupted.load()) {
    if (pump.failed()) return false;
    ::usleep(10'000);
  }
  return !pump.failed();
}

int run_list(const Options& opt) {
  DeviceSpec spec;
  if (const std::string err = parse_device_spec(opt.device, spec); !err.empty()) {
    std::fprintf(stderr, "vf2ctl falcon: %s\n", err.c_str());
    return kExitUsage;
  }
  const auto cfg = load_config_file(opt.config);
  if (!cfg) return kExitFailed;
  struct Entry {
    std::string serial, description, firmware, detail;
    int bus = 0, address = 0;
  };
  std::vector<Entry> entries;
  std::string enum_error;
  // Firmware state: the loader's probe only (no image), so nothing is uploaded and a running firmware is left alone.
  auto probe = [&](const DeviceSpec& s, Entry& e) {
    auto falcon = cfg->falcon;
    falcon.firmware_path.clear();
    FalconBackend b(s, falcon);
    FalconPump pump(b);
    const std::string err = pump.bring_up();
    if (err.empty()) {
      e.firmware = "running";
    } else if (b.device().state() == vf2::hal::HapticState::Fault &&
               err.find("no firmware image is configured") != std::string::npos) {
      e.firmware = "not loaded";
      e.detail = "no answer to runtime packets: load it with `vf2ctl falcon firmware`";
    } else {
      e.firmware = "unknown";
      e.detail = err;
    }
    pump.stop();
  };
  if (spec.kind == DeviceSpec::Kind::Mock) {
    Entry e;
    e.serial = spec.mock.serial;
    e.description = "mock Falcon (MockFalcon on an in-memory FtdiWire)";
    probe(spec, e);
    entries.push_back(e);
  } else {
    for (const auto& d : vf2::drivers::falcon::find_falcons(enum_error)) {
      Entry e;
      e.serial = d.serial_number;
      e.description = d.description;
      e.bus = d.bus;
      e.address = d.address;
      if (!d.error.empty()) {
        e.firmware = "unknown";
        e.detail = d.error;
      } else {
        DeviceSpec one;
        one.serial = d.serial_number;
        probe(one, e);
      }
      entries.push_back(e);
    }
  }
  if (opt.json) {
    Json doc;
    doc["falcons"] = Json::array();
    for (const auto& e : entries)
      doc["falcons"].push_back({{"serial", e.serial},
                                {"description", e.description},
                                {"bus", e.bus},
                                {"address", e.address},
                                {"firmware", e.firmware},
                                {"detail", e.detail}});
    doc["count"] = entries.size();
    doc["error"] = enum_error;
    std::puts(vf2::tools::json_text(doc).c_str());
  } else {
    if (!enum_error.empty()) std::printf("%s\n", enum_error.c_str());
    if (entries.empty())
      std::printf("no Falcon found (USB 0403:cb48): check the cable and the power supply, `lsusb`, and the udev rule\n");
    for (const auto& e : entries)
      std::printf("%s  serial %s  bus %03d device %03d  firmware %s%s%s\n", e.description.c_str(),
                  e.serial.empty() ? "(unreadable)" : e.serial.c_str(), e.bus, e.address, e.firmware.c_str(),
                  e.detail.empty() ? "" : ": ", e.detail.c_str());
  }
  return entries.empty() ? kExitFailed : kExitOk;
}

int run_firmware(const Options& opt) {
  Opened o;
  if (const int rc = open_device(opt, o); rc != kExitOk) return rc;
  auto& b = *o.backend;
  const std::string path = b.config().firmware_path;
  std::size_t total = 0;
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (in) total = static_cast<std::size_t>(in.tellg());
  }
  FalconPump pump(b);
  Json doc;
  doc["device"] = b.name();
  doc["image"] = path;
  doc["image_bytes"] = total;
  const auto t0 = steady_ns();
  const std::string err = pump.bring_up([&](std::size_t up, std::size_t) {
    if (up == 0 || total == 0) return;
    std::fprintf(stderr, "firmware: %zu of %zu bytes (%.0f %%)\n", up, total, 100.0 * static_cast<double>(up) / static_cast<double>(total));
  });
  const double seconds = static_cast<double>(steady_ns() - t0) * 1e-9;
  const auto& loader = b.device().loader();
  if (err.empty() && pump.firmware_uploaded())
    std::fprintf(stderr, "firmware: %zu of %zu bytes (100 %%), the firmware answers\n", loader.bytes_uploaded(), total);
  doc["result"] = !err.empty() ? "failed" : pump.firmware_uploaded() ? "loaded" : "already running";
  doc["bytes_uploaded"] = loader.bytes_uploaded();
  doc["failed_attempts"] = loader.attempts();  // the loader counts the attempts that failed
  doc["handshake_tries"] = loader.handshake_tries();
  doc["seconds"] = rounded(seconds, 3);
  doc["error"] = err;
  doc["ok"] = err.empty();
  if (!opt.json) {
    if (!err.empty()) std::printf("firmware: FAILED: %s\n", err.c_str());
    else if (pump.firmware_uploaded())
      std::printf("firmware: %zu bytes loaded into %s in %.2f s (attempt %d); it answers runtime packets\n",
                  loader.bytes_uploaded(), b.name().c_str(), seconds, loader.attempts() + 1);
    else
      std::printf("firmware: already running on %s; nothing loaded (it is lost at every power cycle)\n", b.name().c_str());
  }
  finish(pump, b, doc, opt.json);
  return err.empty() ? kExitOk : kExitFailed;
}

// Homing while the pump runs idle (the driver sends the homing bit and lights red until every motor is homed).
bool wait_homed(FalconPump& pump, double timeout_s, bool json) {
  if (pump.snapshot().homed) return true;
  if (!json) std::printf("homing: pull the grip all the way out toward you, then push it back in (red LED -> green)\n");
  std::fflush(stdout);
  const auto end = steady_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (steady_ns() < end && !g_falcon_interrupted.load() && !pump.failed()) {
    if (pump.snapshot().homed) return true;
    ::usleep(10'000);
  }
  return pump.snapshot().homed;
}

int run_home(const Options& opt) {
  Opened o;
  if (const int rc = open_device(opt, o); rc != kExitOk) return rc;
  FalconPump pump(*o.backend);
  Json doc;
  if (const int rc = bring_up(opt, *o.backend, pump, doc, "home"); rc != kExitOk) return rc;
  pump.start(FalconPump::Mode::Idle);
  const auto t0 = steady_ns();
  const bool homed = wait_homed(pump, opt.timeout_s, opt.json);
  const auto snap = pump.snapshot();
  doc["homed"] = homed;
  doc["seconds"] = rounded(static_cast<double>(steady_ns() - t0) * 1e-9, 3);
  doc["position_mm"] = homed ? position_json(snap.position_m) : Json(nullptr);
  doc["interrupted"] = g_falcon_interrupted.load();
  doc["error"] = pump.failed() ? pump.failure() : "";
  if (!opt.json) {
    if (homed) std::printf("homed: every motor passed its index; position %s\n", mm3(snap.position_m).c_str());
    else if (pump.failed()) std::printf("homing FAILED: %s\n", pump.failure().c_str());
    else std::printf("NOT homed within %.0f s%s\n", opt.timeout_s, g_falcon_interrupted.load() ? " (interrupted)" : "");
  }
  finish(pump, *o.backend, doc, opt.json);
  return homed ? kExitOk : kExitFailed;
}

int run_live(const Options& opt) {
  Opened o;
  if (const int rc = open_device(opt, o); rc != kExitOk) return rc;
  FalconPump pump(*o.backend);
  Json doc;
  if (const int rc = bring_up(opt, *o.backend, pump, doc, "live"); rc != kExitOk) return rc;
  pump.start(FalconPump::Mode::Idle);
  const double seconds = opt.seconds < 0 ? 0.0 : opt.seconds;  // 0 = until Ctrl-C
  const auto t0 = steady_ns();
  const auto period = static_cast<std::int64_t>(1e9 / opt.rate_hz);
  auto next = t0;
  std::uint32_t seen = 0;
  doc["samples"] = Json::array();
  if (!opt.json) std::printf("live (Ctrl-C ends%s):\n", seconds > 0 ? " early" : "");
  while (!g_falcon_interrupted.load() && !pump.failed() && (seconds == 0.0 || steady_ns() - t0 < static_cast<std::int64_t>(seconds * 1e9))) {
    next += period;
    while (steady_ns() < next && !g_falcon_interrupted.load()) ::usleep(2'000);
    const auto s = pump.snapshot();
    if (s.ticks == 0) continue;
    seen |= s.buttons;
    const double t = static_cast<double>(steady_ns() - t0) * 1e-9;
    if (opt.json) {
      doc["samples"].push_back({{"t_s", rounded(t, 3)},
                                {"position_mm", position_json(s.position_m)},
                                {"buttons", s.buttons},
                                {"encoders", {s.encoders[0], s.encoders[1], s.encoders[2]}},
                                {"homed", s.homed}});
    } else {
      std::printf("%7.2f s  %s  buttons %-7s  encoders %6d %6d %6d  %s\n", t, mm3(s.position_m).c_str(),
                  button_text(s.buttons).c_str(), s.encoders[0], s.encoders[1], s.encoders[2],
                  s.homed ? "homed" : "NOT homed (relative)");
      std::fflush(stdout);
    }
  }
  const auto s = pump.snapshot();
  doc["packets"] = s.packets;
  doc["bad_packets"] = s.bad_packets;
  doc["buttons_seen"] = seen;
  doc["interrupted"] = g_falcon_interrupted.load();
  doc["error"] = pump.failed() ? pump.failure() : "";
  const bool ok = !pump.failed() && s.packets > 0;
  doc["ok"] = ok;
  if (!opt.json) {
    if (pump.failed()) std::printf("live FAILED: %s\n", pump.failure().c_str());
    std::printf("%llu packets, %llu bad\n", static_cast<unsigned long long>(s.packets), static_cast<unsigned long long>(s.bad_packets));
  }
  finish(pump, *o.backend, doc, opt.json);
  return ok ? kExitOk : kExitFailed;
}

int run_led(const Options& opt) {
  Opened o;
  if (const int rc = open_device(opt, o); rc != kExitOk) return rc;
  FalconPump pump(*o.backend);
  Json doc;
  if (const int rc = bring_up(opt, *o.backend, pump, doc, "led"); rc != kExitOk) return rc;
  const std::vector<std::uint8_t> steps{fp::kLedRed, fp::kLedGreen, fp::kLedBlue, fp::kLedMask, 0};
  const std::vector<const char*> names{"red", "green", "blue", "red+green+blue", "off"};
  pump.start(FalconPump::Mode::Leds, {}, steps, opt.step_s);
  doc["step_s"] = opt.step_s;
  doc["steps"] = Json::array();
  bool ok = true;
  for (std::size_t i = 0; i < steps.size() && ok; ++i) {
    if (!opt.json) {
      std::printf("LED: %s (%.1f s)\n", names[i], opt.step_s);
      std::fflush(stdout);
    }
    ok = wait_running(pump, opt.step_s) && !g_falcon_interrupted.load();
    if (ok) doc["steps"].push_back(names[i]);
  }
  doc["interrupted"] = g_falcon_interrupted.load();
  doc["error"] = pump.failed() ? pump.failure() : "";
  doc["ok"] = ok;
  if (!opt.json) {
    if (pump.failed()) std::printf("led test FAILED: %s\n", pump.failure().c_str());
    else if (ok) std::printf("led test: each LED lit in turn — check each by eye\n");
  }
  finish(pump, *o.backend, doc, opt.json);
  return ok ? kExitOk : kExitFailed;
}

int run_buttons(const Options& opt) {
  Opened o;
  if (const int rc = open_device(opt, o); rc != kExitOk) return rc;
  FalconPump pump(*o.backend);
  Json doc;
  if (const int rc = bring_up(opt, *o.backend, pump, doc, "buttons"); rc != kExitOk) return rc;
  pump.start(FalconPump::Mode::Idle);
  const double seconds = opt.seconds < 0 ? 30.0 : opt.seconds;
  if (!opt.json) {
    std::printf("press and release each grip button once (expected: %s), within %.0f s\n", button_text(static_cast<std::uint32_t>(opt.expect_mask)).c_str(), seconds);
    std::fflush(stdout);
  }
  const auto t0 = steady_ns();
  std::array<double, 4> pressed{-1, -1, -1, -1}, released{-1, -1, -1, -1};
  std::uint32_t last = 0;
  auto done = [&] {
    for (int i = 0; i < 4; ++i)
      if ((opt.expect_mask & (1 << i)) && released[static_cast<std::size_t>(i)] < 0) return false;
    return true;
  };
  while (!g_falcon_interrupted.load() && !pump.failed() && !done() &&
         steady_ns() - t0 < static_cast<std::int64_t>(seconds * 1e9)) {
    const auto s = pump.snapshot();
    const double t = static_cast<double>(steady_ns() - t0) * 1e-9;
    for (std::size_t i = 0; i < 4; ++i) {
      const bool now_down = (s.buttons >> i) & 1U, was_down = (last >> i) & 1U;
      if (now_down && !was_down && pressed[i] < 0) {
        pressed[i] = t;
        if (!opt.json) std::printf("button %zu pressed at %.2f s\n", i + 1, t);
      }
      if (!now_down && was_down && pressed[i] >= 0 && released[i] < 0) {
        released[i] = t;
        if (!opt.json) std::printf("button %zu released at %.2f s\n", i + 1, t);
      }
    }
    std::fflush(stdout);
    last = s.buttons;
    ::usleep(5'000);
  }
  doc["buttons"] = Json::array();
  Json missing = Json::array();
  for (std::size_t i = 0; i < 4; ++i) {
    doc["buttons"].push_back({{"button", i + 1},
                              {"pressed_s", pressed[i] < 0 ? Json(nullptr) : Json(rounded(pressed[i], 3))},
                              {"released_s", released[i] < 0 ? Json(nullptr) : Json(rounded(released[i], 3))}});
    if ((opt.expect_mask & (1 << i)) && released[i] < 0) missing.push_back(i + 1);
  }
  doc["missing"] = missing;
  doc["error"] = pump.failed() ? pump.failure() : "";
  const bool ok = missing.empty() && !pump.failed();
  doc["ok"] = ok;
  if (!opt.json) {
    if (pump.failed()) std::printf("button test FAILED: %s\n", pump.failure().c_str());
    else if (ok) std::printf("button test passed: every expected button pressed and released\n");
    else std::printf("button test FAILED: not seen pressed and released: %s\n", missing.dump().c_str());
  }
  finish(pump, *o.backend, doc, opt.json);
  return ok ? kExitOk : kExitFailed;
}

int run_force(const Options& opt) {
  Opened o;
  if (const int rc = open_device(opt, o); rc != kExitOk) return rc;
  auto& b = *o.backend;
  FalconPump pump(b);
  Json doc;
  if (const int rc = bring_up(opt, b, pump, doc, "force"); rc != kExitOk) return rc;
  const auto& fc = b.config();
  ForceLaw law;
  law.spring_n_per_m = opt.spring_n_per_mm * 1e3;
  law.wall = !opt.no_wall;
  law.wall_z_m = opt.wall_z_mm * 1e-3;
  law.wall_n_per_m = opt.wall_n_per_mm * 1e3;
  doc["spring_n_per_mm"] = opt.spring_n_per_mm;
  doc["wall"] = law.wall ? Json{{"z_mm", opt.wall_z_mm}, {"n_per_mm", opt.wall_n_per_mm}} : Json(nullptr);
  doc["limits_n"] = {rounded(fc.max_force_xy_n, 3), rounded(fc.max_force_xy_n, 3), rounded(fc.max_force_z_n, 3)};
  // Homing first: the driver commands no force before every motor is homed (it sends the homing bit and
  // zero motor commands meanwhile), so the pump can run the force law from the start.
  FalconPump& force_pump = pump;
  force_pump.start(FalconPump::Mode::Force, law);
  const bool homed = !fc.homing.required || wait_homed(force_pump, opt.timeout_s, opt.json);
  if (!homed || force_pump.failed()) {
    doc["ok"] = false;
    doc["homed"] = homed;
    doc["error"] = force_pump.failed() ? force_pump.failure() : "not homed: no force before homing";
    if (!opt.json) std::printf("force test NOT started: %s\n", doc["error"].get<std::string>().c_str());
    finish(force_pump, b, doc, opt.json);
    return kExitFailed;
  }
  const double seconds = opt.seconds < 0 ? 10.0 : opt.seconds;
  if (!opt.json) {
    std::printf("force: spring %.3f N/mm to the centre", opt.spring_n_per_mm);
    if (law.wall) std::printf(", wall at z = %.1f mm (%.3f N/mm)", opt.wall_z_mm, opt.wall_n_per_mm);
    std::printf("; limits %.2f N (%.2f kgf) on x/y, %.2f N (%.2f kgf) on z ([falcon.force]); %s\n", fc.max_force_xy_n,
                fc.max_force_xy_n / kKgf, fc.max_force_z_n, fc.max_force_z_n / kKgf,
                seconds > 0 ? (std::to_string(static_cast<int>(seconds)) + " s, Ctrl-C stops").c_str() : "until Ctrl-C");
    std::fflush(stdout);
  }
  const auto t0 = steady_ns();
  auto next_print = t0;
  while (!g_falcon_interrupted.load() && !force_pump.failed() &&
         (seconds == 0.0 || steady_ns() - t0 < static_cast<std::int64_t>(seconds * 1e9))) {
    ::usleep(10'000);
    if (!opt.json && steady_ns() >= next_print) {
      const auto s = force_pump.snapshot();
      std::printf("%6.1f s  %s  force (%+6.2f, %+6.2f, %+6.2f) N requested\n", static_cast<double>(steady_ns() - t0) * 1e-9,
                  mm3(s.position_m).c_str(), s.force_n[0], s.force_n[1], s.force_n[2]);
      std::fflush(stdout);
      next_print += 500'000'000;
    }
  }
  const bool failed = force_pump.failed();
  const auto s = force_pump.snapshot();
  force_pump.stop();
  doc["seconds"] = rounded(static_cast<double>(steady_ns() - t0) * 1e-9, 3);
  doc["interrupted"] = g_falcon_interrupted.load();
  doc["law_max_n"] = {rounded(force_pump.law_max_abs_n(0), 3), rounded(force_pump.law_max_abs_n(1), 3),
                      rounded(force_pump.law_max_abs_n(2), 3)};
  doc["max_motor_command"] = force_pump.max_abs_motor();
  doc["saturated_writes"] = s.saturated;
  doc["error"] = failed ? force_pump.failure() : "";
  const bool ok = !failed && force_pump.zero_force_sent();
  doc["ok"] = ok;
  if (!opt.json) {
    if (failed) std::printf("force test FAILED: %s\n", force_pump.failure().c_str());
    std::printf("largest force the law asked for: (%.2f, %.2f, %.2f) N; the driver clamps each axis to the limits\n",
                force_pump.law_max_abs_n(0), force_pump.law_max_abs_n(1), force_pump.law_max_abs_n(2));
  }
  finish(force_pump, b, doc, opt.json);
  return ok ? kExitOk : kExitFailed;
}

const Registrar reg([](CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<Options>();
  CLI::App* f = app.add_subcommand("falcon", "commission the haptic device: list, firmware, home, live, led, buttons, force");
  f->require_subcommand(1);
  f->add_option("--device", opt->device, "usb (first Falcon), usb:SERIAL, or mock[:OPTIONS] (see tools/README.md)");
  f->add_option("--config", opt->config, "configuration file whose [falcon] is used (default: the built-in one)");
  f->add_option("--firmware", opt->firmware, "firmware image to load (default: [falcon] firmware_path)");
  f->add_flag("--json", opt->json, "machine-readable output");
  auto run = [&exit_code](int (*fn)(const Options&), std::shared_ptr<Options> o) {
    return [fn, o, &exit_code] {
      install_interrupt_handler();
      exit_code = fn(*o);
    };
  };
  f->add_subcommand("list", "the Falcons on USB: serial, firmware running or not")->callback(run(run_list, opt));
  f->add_subcommand("firmware", "load the firmware (progress on stderr)")->callback(run(run_firmware, opt));
  CLI::App* home = f->add_subcommand("home", "home the motors: pull the grip out and push it in");
  home->add_option("--timeout-s", opt->timeout_s, "give up after this long (default 60)")->check(CLI::Range(0.1, 3600.0));
  home->callback(run(run_home, opt));
  CLI::App* live = f->add_subcommand("live", "position, buttons and encoder counts, live");
  live->add_option("--seconds", opt->seconds, "stop after this long (default: at Ctrl-C)")->check(CLI::Range(0.0, 86400.0));
  live->add_option("--rate-hz", opt->rate_hz, "lines per second (default 10)")->check(CLI::Range(0.5, 100.0));
  live->callback(run(run_live, opt));
  CLI::App* led = f->add_subcommand("led", "light red, green, blue, all, then none");
  led->add_option("--step-s", opt->step_s, "seconds per LED state (default 1)")->check(CLI::Range(0.05, 60.0));
  led->callback(run(run_led, opt));
  CLI::App* buttons = f->add_subcommand("buttons", "press each grip button once: which were seen");
  buttons->add_option("--seconds", opt->seconds, "give up after this long (default 30)")->check(CLI::Range(0.1, 3600.0));
  buttons->add_option("--expect", opt->expect_mask, "bit mask of the buttons to test (default 15: all four)")
      ->check(CLI::Range(1, 15));
  buttons->callback(run(run_buttons, opt));
  CLI::App* force = f->add_subcommand("force", "a spring to the centre and a wall to feel, within [falcon.force]'s limits");
  force->add_option("--seconds", opt->seconds, "how long (default 10; 0 = until Ctrl-C)")->check(CLI::Range(0.0, 86400.0));
  force->add_option("--spring-n-per-mm", opt->spring_n_per_mm, "spring to the centre (default 0.1 N/mm)")
      ->check(CLI::Range(0.0, 2.0));
  force->add_option("--wall-z-mm", opt->wall_z_mm, "the wall's plane: pushing the grip in below this z meets it (default -20)")
      ->check(CLI::Range(-40.0, 40.0));
  force->add_option("--wall-n-per-mm", opt->wall_n_per_mm, "the wall's stiffness (default 1 N/mm)")->check(CLI::Range(0.0, 5.0));
  force->add_flag("--no-wall", opt->no_wall, "the spring only");
  force->add_option("--home-timeout-s", opt->timeout_s, "homing first, at most this long (default 60)")
      ->check(CLI::Range(0.1, 3600.0));
  force->callback(run(run_force, opt));
});

}  // namespace
}  // namespace vf2ctl
