// vf2ctl robot --port P …: commissioning the robot link one request at a time, before the daemon runs.
//   ping [--count N]        $Q → $S round trips: the measured cycle against the wire-time limit at the baud
//   state                   joints (the controller's and the model's), status flags
//   hold | override PCT     $H / $V, each acknowledged
//   jog --joint J --step-deg D   one joint by a small step at a low override, only while a key is held
//   check-model [--poses FILE]   moves (key held) to each pose, compares vf2's model with the controller's
//                           own flange pose ($P → $C, protocol v1.1) and names the parameter that explains it
// Blocking and allocating (a commissioning tool, never the real-time path). The dead-man is the terminal:
// every byte on stdin (a held key repeats) keeps it alive for --deadman-ms; silence, end of input, an error
// or the end of the motion sends `$H` at once.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "config_file.hpp"
#include "falcon_session.hpp"
#include "model_check.hpp"
#include "vf2/drivers/serial/serial_factory.hpp"
#include "vf2/hal/line_protocol.hpp"
#include "vf2/tools/json_out.hpp"
#include "vf2/tools/steady_ns.hpp"

namespace vf2ctl {
namespace {

namespace line = vf2::hal::line;
using vf2::hal::Nanoseconds;
using vf2::tools::Json;
using vf2::tools::rounded;
constexpr double kDeg = vf2::kDegToRad;

using vf2::tools::steady_ns;

struct Options {
  std::string port;
  std::uint32_t baud = 0;  // 0 = the configuration's
  std::string config;
  bool json = false;
  int count = 10;
  int percent = 10;
  int joint = 0;
  double step_deg = 0.0;
  int deadman_ms = 700;
  std::string poses_file;
  double tolerance_mm = 1.0;
  double tolerance_deg = 0.2;
  int flange_frame = 10;
  double timeout_ms = 0.0;  // reply timeout; 0 = derived from the baud
  std::string deadman = "key";      // key | falcon
  std::string falcon_device = "usb";
  int falcon_button = 1;
};

// One request, its reply: the line protocol over a blocking stream.
class RobotClient {
 public:
  RobotClient(std::unique_ptr<vf2::hal::ByteStream> stream, std::uint32_t baud, double response_time_s, double timeout_ms)
      : stream_(std::move(stream)),
        baud_(baud),
        response_ns_(static_cast<Nanoseconds>(response_time_s * 1e9)),
        fixed_timeout_ns_(static_cast<Nanoseconds>(timeout_ms * 1e6)) {}

  [[nodiscard]] std::string open() {
    if (stream_->open() != vf2::hal::StreamError::Ok) return std::string(stream_->detail());
    stream_->discard_input();
    return "";
  }

  // Wire time of the request and the reply at the baud, plus the controller's response time.
  [[nodiscard]] Nanoseconds expected(line::FrameType req, line::FrameType reply) const {
    return line::wire_time(line::frame_bytes(req) + line::frame_bytes(reply), baud_) + response_ns_;
  }

  struct Reply {
    std::optional<line::Frame> frame;  // the answer (or a $E naming the request)
    Nanoseconds cycle = 0;             // first byte written → CR of the reply read
    std::string error;                 // why there is none
  };

  // A frame that has no reply ($J): written, not waited for.
  [[nodiscard]] std::string send(line::Frame request) {
    request.seq = seq_ = line::next_seq(seq_);
    line::FrameBuffer buf{};
    const std::size_t n = line::format_frame(buf, request);
    if (n == 0) return "the request cannot be sent (a value beyond what the protocol carries)";
    std::size_t sent = 0;
    for (int tries = 0; sent < n && tries < 100; ++tries) {
      const auto w = stream_->write(std::span<const std::uint8_t>(buf.data() + sent, n - sent), 5'000'000);
      if (!w.ok()) return std::string("write failed: ") + vf2::hal::to_string(w.error) + " " + std::string(stream_->detail());
      sent += w.bytes;
    }
    return sent == n ? "" : "the output buffer stayed full";
  }

  Reply exchange(line::Frame request, line::FrameType reply_type) {
    request.seq = seq_ = line::next_seq(seq_);
    Reply out;
    line::FrameBuffer buf{};
    const std::size_t n = line::format_frame(buf, request);
    if (n == 0) {
      out.error = "the request cannot be sent (a value beyond what the protocol carries)";
      return out;
    }
    const Nanoseconds timeout =
        fixed_timeout_ns_ > 0 ? fixed_timeout_ns_ : expected(request.type, reply_type) * 3 / 2 + 5'000'000 + 20'000'000;
    const Nanoseconds start = steady_ns();
    std::size_t sent = 0;
    while (sent < n) {
      const auto w = stream_->write(std::span<const std::uint8_t>(buf.data() + sent, n - sent), 5'000'000);
      if (!w.ok()) {
        out.error = std::string("write failed: ") + vf2::hal::to_string(w.error) + " " + std::string(stream_->detail());
        return out;
      }
      sent += w.bytes;
      if (steady_ns() - start > timeout) {
        out.error = "the request could not be written within the reply timeout";
        return out;
      }
    }
    std::uint8_t byte = 0;
    while (true) {
      const Nanoseconds left = start + timeout - steady_ns();
      if (left <= 0) {
        out.error = "no reply within " + vf2::config::echo_number(rounded(static_cast<double>(timeout) / 1e6, 3)) +
                    (fixed_timeout_ns_ > 0 ? " ms (--timeout-ms)" : " ms (1.5 x the wire time + response time + 25 ms)");
        return out;
      }
      const auto r = stream_->read(std::span<std::uint8_t>(&byte, 1), std::min<Nanoseconds>(left, 10'000'000));
      if (!r.ok()) {
        out.error = std::string("read failed: ") + vf2::hal::to_string(r.error) + " " + std::string(stream_->detail());
        return out;
      }
      if (r.bytes == 0 || !assembler_.push(byte)) continue;
      const auto parsed = line::parse_frame(assembler_.line());
      if (!parsed.ok()) {
        ++malformed_;
        continue;
      }
      if (parsed.frame.seq != request.seq) continue;  // a late answer to an earlier request
      if (parsed.frame.type != reply_type && parsed.frame.type != line::FrameType::Error) continue;
      out.frame = parsed.frame;
      out.cycle = steady_ns() - start;
      return out;
    }
  }

  [[nodiscard]] std::uint64_t malformed() const { return malformed_; }

 private:
  std::unique_ptr<vf2::hal::ByteStream> stream_;
  std::uint32_t baud_;
  Nanoseconds response_ns_;
  Nanoseconds fixed_timeout_ns_;
  std::uint32_t seq_ = 0;
  line::LineAssembler assembler_;
  std::uint64_t malformed_ = 0;
};

line::Frame frame_of(line::FrameType t) {
  line::Frame f{};
  f.type = t;
  return f;
}

std::string flags_text(std::uint16_t f) {
  std::string s;
  auto add = [&](std::uint16_t bit, const char* name) {
    if (f & bit) s += (s.empty() ? "" : ",") + std::string(name);
  };
  add(line::flag::kServoOn, "servo-on");
  add(line::flag::kEStop, "estop");
  add(line::flag::kMoving, "moving");
  add(line::flag::kError, "error");
  add(line::flag::kHolding, "holding");
  add(line::flag::kBufferFull, "buffer-full");
  return s.empty() ? "none" : s;
}

std::string hex8(std::uint32_t code) {
  char b[16];
  std::snprintf(b, sizeof b, "%08X", code);
  return b;
}

// The dead-man: the motion continues only while it is held.
class DeadMan {
 public:
  virtual ~DeadMan() = default;
  // Waits at most `wait_ns` for it to be held; true while it is.
  virtual bool held(Nanoseconds wait_ns) = 0;
  // Why it is not held (asked after held() returned false).
  [[nodiscard]] virtual std::string released_why() const = 0;
};

// The terminal as a dead-man: raw input while a command runs, restored afterwards.
class TerminalDeadMan final : public DeadMan {
 public:
  explicit TerminalDeadMan(int timeout_ms) : timeout_ns_(static_cast<Nanoseconds>(timeout_ms) * 1'000'000) {
    if (::isatty(STDIN_FILENO) && ::tcgetattr(STDIN_FILENO, &saved_) == 0) {
      termios raw = saved_;
      raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));  // ISIG stays: Ctrl-C still interrupts (then $H)
      raw.c_cc[VMIN] = 0;
      raw.c_cc[VTIME] = 0;
      restore_ = ::tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
    }
  }
  ~TerminalDeadMan() override {
    if (restore_) (void)::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  TerminalDeadMan(const TerminalDeadMan&) = delete;
  TerminalDeadMan& operator=(const TerminalDeadMan&) = delete;

  // Reads what is waiting (at most `wait_ns`); true while a byte arrived within the timeout.
  bool held(Nanoseconds wait_ns) override {
    if (g_falcon_interrupted.load()) return false;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(wait_ns / 1'000'000));
    if (ready > 0 && (p.revents & (POLLIN | POLLHUP))) {
      char buf[64];
      const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n > 0) last_ = steady_ns();
      else if (n == 0) eof_ = true;  // input closed: nobody holds a key any more
    }
    return !g_falcon_interrupted.load() && !eof_ && last_ != 0 && steady_ns() - last_ <= timeout_ns_;
  }
  [[nodiscard]] std::string released_why() const override {
    return g_falcon_interrupted.load() ? "interrupted (Ctrl-C)" : eof_ ? "dead-man input ended" : "dead-man released";
  }

 private:
  Nanoseconds timeout_ns_;
  Nanoseconds last_ = 0;
  bool eof_ = false;
  termios saved_{};
  bool restore_ = false;
};

// A Falcon grip button as the dead-man: the Falcon runs on its own 1 kHz service thread (zero force, the
// driver's idle packets), and the button is read from the snapshot it publishes. A lost Falcon is a release.
class FalconDeadMan final : public DeadMan {
 public:
  FalconDeadMan(const DeviceSpec& spec, const vf2::config::FalconConfig& cfg, int button)
      : backend_(spec, cfg), pump_(backend_), mask_(1U << (button - 1)), button_(button) {
    error_ = pump_.bring_up();
    if (error_.empty()) pump_.start(FalconPump::Mode::Idle);
  }
  ~FalconDeadMan() override { pump_.stop(); }
  FalconDeadMan(const FalconDeadMan&) = delete;
  FalconDeadMan& operator=(const FalconDeadMan&) = delete;
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] std::string name() const { return backend_.name(); }

  bool held(Nanoseconds wait_ns) override {
    const Nanoseconds end = steady_ns() + wait_ns;
    while (true) {
      if (!error_.empty() || pump_.failed() || g_falcon_interrupted.load()) return false;
      const auto s = pump_.snapshot();
      if (s.ticks > 0 && (s.buttons & mask_) != 0) return true;
      if (steady_ns() >= end) return false;
      ::usleep(2'000);
    }
  }
  [[nodiscard]] std::string released_why() const override {
    if (g_falcon_interrupted.load()) return "interrupted (Ctrl-C)";
    if (!error_.empty()) return "Falcon dead-man unavailable: " + error_;
    if (pump_.failed()) return "Falcon dead-man lost: " + pump_.failure();
    return "dead-man released (Falcon button " + std::to_string(button_) + ")";
  }
 private:
  FalconBackend backend_;
  FalconPump pump_;
  std::uint32_t mask_;
  int button_;
  std::string error_;
};

// The dead-man the options ask for: the terminal (default) or a Falcon button. nullptr (and why, printed)
// when the Falcon cannot be brought up.
std::unique_ptr<DeadMan> make_deadman(const Options& opt, const vf2::config::Config& cfg) {
  install_interrupt_handler();  // Ctrl-C releases the dead-man (then $H), instead of killing the tool mid-motion
  if (opt.deadman == "key") return std::make_unique<TerminalDeadMan>(opt.deadman_ms);
  DeviceSpec spec;
  if (const std::string err = parse_device_spec(opt.falcon_device, spec); !err.empty()) {
    std::fprintf(stderr, "vf2ctl robot: --falcon-device: %s\n", err.c_str());
    return nullptr;
  }
  auto f = std::make_unique<FalconDeadMan>(spec, cfg.falcon, opt.falcon_button);
  if (!f->error().empty()) {
    std::fprintf(stderr, "vf2ctl robot: the Falcon dead-man cannot be used: %s\n", f->error().c_str());
    return nullptr;
  }
  std::fprintf(stderr, "dead-man: button %d of %s\n", opt.falcon_button, f->name().c_str());
  return f;
}

struct Session {
  Options opt;
  vf2::config::Config cfg;
  std::unique_ptr<RobotClient> client;
};

std::optional<Session> open_session(const Options& opt) {
  auto cfg = load_config_file(opt.config);
  if (!cfg) return std::nullopt;
  Session s{opt, *cfg, nullptr};
  const std::uint32_t baud = opt.baud != 0 ? opt.baud : cfg->robot_link.baud;
  auto stream = vf2::drivers::serial::make_serial_stream(opt.port, baud, cfg->robot_link.backend);
  s.client = std::make_unique<RobotClient>(std::move(stream), baud, cfg->robot_link.response_time_s, opt.timeout_ms);
  if (const std::string err = s.client->open(); !err.empty()) {
    std::fprintf(stderr, "vf2ctl robot: cannot open %s: %s\n", opt.port.c_str(), err.c_str());
    return std::nullopt;
  }
  return s;
}

// $Q → the controller's joints (rad) and flags.
struct State {
  std::array<double, 6> q_controller{};
  std::uint16_t flags = 0;
};
std::optional<State> query(Session& s, std::string& why) {
  const auto r = s.client->exchange(frame_of(line::FrameType::Query), line::FrameType::State);
  if (!r.frame) {
    why = r.error;
    return std::nullopt;
  }
  if (r.frame->type == line::FrameType::Error) {
    why = "the robot answered $E " + hex8(r.frame->code);
    return std::nullopt;
  }
  State st;
  for (std::size_t j = 0; j < 6; ++j) st.q_controller[j] = line::mdeg_to_degrees(r.frame->joints_mdeg[j]) * kDeg;
  st.flags = r.frame->flags;
  return st;
}

bool acknowledged(Session& s, line::Frame request, std::string& why) {
  const auto r = s.client->exchange(request, line::FrameType::Ack);
  if (!r.frame) {
    why = r.error;
    return false;
  }
  if (r.frame->type == line::FrameType::Error) {
    why = "the robot answered $E " + hex8(r.frame->code);
    return false;
  }
  return true;
}

bool send_hold(Session& s, std::string& why) { return acknowledged(s, frame_of(line::FrameType::Hold), why); }

// Streams $J toward `target` (controller joints) while the dead-man is held; $H when it is released,
// the motion ends, time runs out or anything fails. Returns "" on arrival, else why it stopped.
std::string move_to(Session& s, DeadMan& deadman, const std::array<double, 6>& target, double max_travel_rad) {
  std::string why;
  line::Frame speed = frame_of(line::FrameType::Speed);
  speed.speed_percent = s.opt.percent;
  if (!acknowledged(s, speed, why)) return "speed override not acknowledged: " + why;
  line::Frame j = frame_of(line::FrameType::Joint);
  for (std::size_t k = 0; k < 6; ++k)
    if (!line::degrees_to_mdeg(target[k] / kDeg, j.joints_mdeg[k])) return "target beyond what the protocol carries";
  // Generous: the slowest joint of a 6-axis arm of this class at the override, three times, plus 3 s.
  const double slowest_rad_s = 1.0 * s.opt.percent / 100.0;
  const Nanoseconds deadline = steady_ns() + static_cast<Nanoseconds>((3.0 * max_travel_rad / slowest_rad_s + 3.0) * 1e9);
  bool first = true;
  std::string stop_reason;
  while (true) {
    // The first byte may take a moment (the technician reaches for the key): wait up to 5 s for it.
    if (!deadman.held(first ? std::max<Nanoseconds>(5'000'000'000, static_cast<Nanoseconds>(s.opt.deadman_ms) * 1'000'000) : 0)) {
      stop_reason = deadman.released_why();
      break;
    }
    first = false;
    // $J carries no reply; the $Q right after it shows the robot's progress.
    if (const std::string err = s.client->send(j); !err.empty()) {
      stop_reason = "joint target not sent: " + err;
      break;
    }
    const auto st = query(s, why);
    if (!st) {
      stop_reason = "state request failed: " + why;
      break;
    }
    if (st->flags & (line::flag::kError | line::flag::kEStop)) {
      stop_reason = std::string("robot reports ") + flags_text(st->flags);
      break;
    }
    double worst = 0.0;
    for (std::size_t k = 0; k < 6; ++k) worst = std::max(worst, std::abs(st->q_controller[k] - target[k]));
    if (worst < 0.002 * kDeg && !(st->flags & line::flag::kMoving)) break;  // arrived (wire resolution)
    if (steady_ns() > deadline) {
      stop_reason = "the motion took longer than 3 x its expected time";
      break;
    }
  }
  std::string hold_why;
  const bool held = send_hold(s, hold_why);
  if (!stop_reason.empty()) return stop_reason + (held ? "; held ($H acknowledged)" : "; $H NOT acknowledged: " + hold_why);
  if (!held) return "arrived, but $H was not acknowledged: " + hold_why;
  return "";
}

int run_ping(const Options& opt) {
  auto s = open_session(opt);
  if (!s) return kExitFailed;
  const Nanoseconds limit = s->client->expected(line::FrameType::Query, line::FrameType::State);
  std::vector<double> cycles_ms;
  std::vector<std::string> errors;
  for (int i = 0; i < opt.count; ++i) {
    const auto r = s->client->exchange(frame_of(line::FrameType::Query), line::FrameType::State);
    if (r.frame && r.frame->type == line::FrameType::State) cycles_ms.push_back(static_cast<double>(r.cycle) / 1e6);
    else errors.push_back(r.frame ? "$E " + hex8(r.frame->code) : r.error);
  }
  std::sort(cycles_ms.begin(), cycles_ms.end());
  const double limit_ms = static_cast<double>(limit) / 1e6;
  const bool ok = errors.empty() && !cycles_ms.empty();
  if (opt.json) {
    Json doc;
    doc["port"] = opt.port;
    doc["requests"] = opt.count;
    doc["replies"] = cycles_ms.size();
    doc["wire_limit_ms"] = rounded(limit_ms, 3);
    if (cycles_ms.empty()) doc["cycle_ms"] = nullptr;
    else
      doc["cycle_ms"] = {{"min", rounded(cycles_ms.front(), 3)},
                         {"median", rounded(cycles_ms[cycles_ms.size() / 2], 3)},
                         {"max", rounded(cycles_ms.back(), 3)}};
    doc["errors"] = errors;
    doc["ok"] = ok;
    std::puts(vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("robot on %s: %zu of %d state requests answered\n", opt.port.c_str(), cycles_ms.size(), opt.count);
    std::printf("wire limit ($Q 12 + $S 71 bytes at the baud + response time): %s ms\n",
                vf2::config::echo_number(rounded(limit_ms, 3)).c_str());
    if (cycles_ms.empty()) std::printf("cycle: nothing measured\n");
    else
      std::printf("cycle: min %s, median %s, max %s ms\n", vf2::config::echo_number(rounded(cycles_ms.front(), 3)).c_str(),
                  vf2::config::echo_number(rounded(cycles_ms[cycles_ms.size() / 2], 3)).c_str(),
                  vf2::config::echo_number(rounded(cycles_ms.back(), 3)).c_str());
    for (const auto& e : errors) std::printf("error: %s\n", e.c_str());
    if (!cycles_ms.empty() && cycles_ms.front() < limit_ms * 0.9)
      std::printf("note: faster than the wire allows at this baud: the line is not paced (a pty or a wrong --baud)\n");
  }
  return ok ? kExitOk : kExitFailed;
}

int run_state(const Options& opt) {
  auto s = open_session(opt);
  if (!s) return kExitFailed;
  std::string why;
  const auto st = query(*s, why);
  if (!st) {
    std::fprintf(stderr, "vf2ctl robot state: %s\n", why.c_str());
    return kExitFailed;
  }
  Json doc;
  Json qc = Json::array(), qm = Json::array();
  for (std::size_t j = 0; j < 6; ++j) {
    qc.push_back(rounded(st->q_controller[j] / kDeg, 3));
    qm.push_back(rounded(vf2::config::model_joint(s->cfg.robot_link, j, st->q_controller[j]) / kDeg, 3));
  }
  if (opt.json) {
    doc["port"] = opt.port;
    doc["joints_controller_deg"] = qc;
    doc["joints_model_deg"] = qm;
    doc["flags"] = flags_text(st->flags);
    std::puts(vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("joints (controller, deg): %s\n", qc.dump().c_str());
    std::printf("joints (model, deg):      %s\n", qm.dump().c_str());
    std::printf("flags: %s\n", flags_text(st->flags).c_str());
  }
  return kExitOk;
}

int run_simple(const Options& opt, line::Frame request, const char* what) {
  auto s = open_session(opt);
  if (!s) return kExitFailed;
  std::string why;
  if (!acknowledged(*s, request, why)) {
    std::fprintf(stderr, "vf2ctl robot %s: %s\n", what, why.c_str());
    return kExitFailed;
  }
  std::printf("%s: acknowledged\n", what);
  return kExitOk;
}

int run_jog(const Options& opt) {
  if (opt.joint < 1 || opt.joint > 6) {
    std::fprintf(stderr, "vf2ctl robot jog: --joint must be 1..6\n");
    return kExitUsage;
  }
  if (!(std::abs(opt.step_deg) > 0.0) || std::abs(opt.step_deg) > 5.0) {
    std::fprintf(stderr, "vf2ctl robot jog: --step-deg must be non-zero and at most 5 degrees\n");
    return kExitUsage;
  }
  auto s = open_session(opt);
  if (!s) return kExitFailed;
  std::string why;
  const auto st = query(*s, why);
  if (!st) {
    std::fprintf(stderr, "vf2ctl robot jog: %s\n", why.c_str());
    return kExitFailed;
  }
  const std::size_t j = static_cast<std::size_t>(opt.joint - 1);
  const auto& link = s->cfg.robot_link;
  const double from_model = vf2::config::model_joint(link, j, st->q_controller[j]);
  const double to_model = from_model + opt.step_deg * kDeg;
  const auto& spec = s->cfg.robot.joints[j];
  if (to_model < spec.min || to_model > spec.max) {
    std::fprintf(stderr, "vf2ctl robot jog: J%d would go to %s deg, outside its limits [%s, %s] deg: not moved\n",
                 opt.joint, vf2::config::echo_number(rounded(to_model / kDeg, 3)).c_str(),
                 vf2::config::echo_number(rounded(spec.min / kDeg, 3)).c_str(),
                 vf2::config::echo_number(rounded(spec.max / kDeg, 3)).c_str());
    return kExitFailed;
  }
  auto target = st->q_controller;
  target[j] = vf2::config::controller_joint(link, j, to_model);
  const auto deadman = make_deadman(opt, s->cfg);
  if (!deadman) return kExitFailed;
  std::fprintf(stderr, "hold %s to move J%d by %s deg at %d %% (release to stop)\n",
               opt.deadman == "key" ? "a key" : ("Falcon button " + std::to_string(opt.falcon_button)).c_str(), opt.joint,
               vf2::config::echo_number(opt.step_deg).c_str(), opt.percent);
  const std::string stopped = move_to(*s, *deadman, target, std::abs(opt.step_deg) * kDeg);
  if (!stopped.empty()) {
    std::printf("J%d not jogged: %s\n", opt.joint, stopped.c_str());
    return kExitFailed;
  }
  std::printf("J%d jogged %s deg: %s -> %s deg (model); held ($H acknowledged)\n", opt.joint,
              vf2::config::echo_number(opt.step_deg).c_str(), vf2::config::echo_number(rounded(from_model / kDeg, 3)).c_str(),
              vf2::config::echo_number(rounded(to_model / kDeg, 3)).c_str());
  return kExitOk;
}

// N closed-loop exchanges as the daemon makes them ($J + $Q back to back, wait for the $S), the $J asking
// the robot to stay where it is: the cycle distribution against the wire limit and the reply timeout.
int run_link_test(const Options& opt) {
  auto s = open_session(opt);
  if (!s) return kExitFailed;
  const auto& link = s->cfg.robot_link;
  std::string why;
  const auto here = query(*s, why);
  if (!here) {
    std::fprintf(stderr, "vf2ctl link-test: %s\n", why.c_str());
    return kExitFailed;
  }
  line::Frame j = frame_of(line::FrameType::Joint);
  for (std::size_t k = 0; k < 6; ++k) (void)line::degrees_to_mdeg(here->q_controller[k] / kDeg, j.joints_mdeg[k]);
  const std::uint32_t baud = opt.baud != 0 ? opt.baud : link.baud;
  const double limit_ms =
      static_cast<double>(line::closed_loop_exchange_time(baud, static_cast<Nanoseconds>(link.response_time_s * 1e9))) / 1e6;
  vf2::config::RobotLinkConfig at_baud = link;
  at_baud.baud = baud;
  const double timeout_ms = vf2::config::effective_reply_timeout_s(at_baud) * 1e3;
  std::vector<double> cycles;
  int lost = 0, refused = 0;
  for (int i = 0; i < opt.count; ++i) {
    const Nanoseconds start = steady_ns();
    if (const std::string err = s->client->send(j); !err.empty()) {
      std::fprintf(stderr, "vf2ctl link-test: %s\n", err.c_str());
      return kExitFailed;
    }
    const auto r = s->client->exchange(frame_of(line::FrameType::Query), line::FrameType::State);
    const double ms = static_cast<double>(steady_ns() - start) / 1e6;
    if (!r.frame) ++lost;
    else if (r.frame->type == line::FrameType::Error) ++refused;
    else if (ms > timeout_ms) ++lost;  // answered, but later than the daemon would wait
    else cycles.push_back(ms);
    const double rest_ms = link.period_s * 1e3 - ms;  // not sooner than the period, as the daemon
    if (rest_ms > 0) ::usleep(static_cast<useconds_t>(rest_ms * 1e3));
  }
  std::string hold_why;
  const bool held = send_hold(*s, hold_why);
  std::sort(cycles.begin(), cycles.end());
  auto pct = [&](double p) { return cycles[std::min(cycles.size() - 1, static_cast<std::size_t>(p * static_cast<double>(cycles.size())))]; };
  const bool fits = lost == 0 && refused == 0 && !cycles.empty();
  std::string advice;
  if (cycles.empty()) advice = "no exchange completed: check the cable, the port, the baud on both ends and that VF2LINK runs";
  else if (lost > 0)
    advice = "replies later than the reply timeout (" + vf2::config::echo_number(rounded(timeout_ms, 3)) +
             " ms): raise robot_link.baud if the option board allows (RC5: at most 38400), or set reply_timeout_ms >= " +
             vf2::config::echo_number(std::ceil(pct(0.99) * 1.2));
  else if (refused > 0) advice = "the robot refused the hold-position target ($E): clear its error on the pendant";
  else if (link.mode == vf2::config::RobotLinkMode::ClosedLoop && pct(0.5) > link.period_s * 1e3)
    advice = "closed loop will run at the line's pace, one exchange per ~" + vf2::config::echo_number(rounded(pct(0.5), 1)) +
             " ms (period_ms " + vf2::config::echo_number(link.period_s * 1e3) + " is only the minimum cycle)";
  if (opt.json) {
    Json doc;
    doc["port"] = opt.port;
    doc["baud"] = baud;
    doc["exchanges"] = opt.count;
    doc["completed"] = cycles.size();
    doc["lost"] = lost;
    doc["refused"] = refused;
    doc["wire_limit_ms"] = rounded(limit_ms, 3);
    doc["reply_timeout_ms"] = rounded(timeout_ms, 3);
    if (cycles.empty()) doc["cycle_ms"] = nullptr;
    else
      doc["cycle_ms"] = {{"min", rounded(cycles.front(), 3)}, {"p50", rounded(pct(0.5), 3)}, {"p99", rounded(pct(0.99), 3)},
                         {"max", rounded(cycles.back(), 3)}};
    doc["fits"] = fits;
    doc["advice"] = advice;
    doc["held"] = held;
    std::puts(vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("link-test on %s at %u baud: %zu of %d exchanges completed, %d lost, %d refused\n", opt.port.c_str(), baud,
                cycles.size(), opt.count, lost, refused);
    std::printf("wire limit ($J 66 + $Q 12 + $S 71 bytes + response time): %s ms; reply timeout %s ms\n",
                vf2::config::echo_number(rounded(limit_ms, 3)).c_str(), vf2::config::echo_number(rounded(timeout_ms, 3)).c_str());
    if (cycles.empty()) std::printf("cycle: nothing measured\n");
    else
      std::printf("cycle: min %s, p50 %s, p99 %s, max %s ms\n", vf2::config::echo_number(rounded(cycles.front(), 3)).c_str(),
                  vf2::config::echo_number(rounded(pct(0.5), 3)).c_str(), vf2::config::echo_number(rounded(pct(0.99), 3)).c_str(),
                  vf2::config::echo_number(rounded(cycles.back(), 3)).c_str());
    std::printf("verdict: %s%s%s\n", fits ? "the link fits this configuration" : "the link does NOT fit",
                advice.empty() ? "" : "; ", advice.c_str());
    std::printf("%s\n", held ? "held ($H acknowledged)" : ("$H NOT acknowledged: " + hold_why).c_str());
  }
  return fits ? kExitOk : kExitFailed;
}

std::optional<std::vector<std::array<double, 6>>> read_poses(const std::string& path) {
  if (path.empty()) return builtin_check_poses_deg();
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "vf2ctl robot check-model: cannot open %s\n", path.c_str());
    return std::nullopt;
  }
  std::vector<std::array<double, 6>> out;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    if (text.empty() || text[0] == '#') continue;
    std::istringstream ss(text);
    std::array<double, 6> q{};
    for (double& v : q) ss >> v;
    std::string rest;
    if (!ss || (ss >> rest)) {
      std::fprintf(stderr, "vf2ctl robot check-model: %s:%d: expected six joint angles in degrees (J1..J6)\n",
                   path.c_str(), line_no);
      return std::nullopt;
    }
    out.push_back(q);
  }
  return out;
}

int run_check_model(const Options& opt) {
  const auto poses_deg = read_poses(opt.poses_file);
  if (!poses_deg) return kExitUsage;
  auto s = open_session(opt);
  if (!s) return kExitFailed;
  const auto& link = s->cfg.robot_link;
  const auto deadman = make_deadman(opt, s->cfg);
  if (!deadman) return kExitFailed;
  std::vector<ModelCheckPose> samples;
  std::string why;
  for (std::size_t i = 0; i < poses_deg->size(); ++i) {
    const auto st = query(*s, why);
    if (!st) {
      std::fprintf(stderr, "vf2ctl robot check-model: %s\n", why.c_str());
      return kExitFailed;
    }
    std::array<double, 6> target{};
    double travel = 0.0;
    for (std::size_t j = 0; j < 6; ++j) {
      const double q = (*poses_deg)[i][j] * kDeg;
      const auto& spec = s->cfg.robot.joints[j];
      if (q < spec.min || q > spec.max) {
        std::fprintf(stderr, "vf2ctl robot check-model: pose %zu: J%zu = %s deg is outside the model's limits\n", i + 1,
                     j + 1, vf2::config::echo_number((*poses_deg)[i][j]).c_str());
        return kExitUsage;
      }
      target[j] = vf2::config::controller_joint(link, j, q);
      travel = std::max(travel, std::abs(target[j] - st->q_controller[j]));
    }
    std::fprintf(stderr, "pose %zu of %zu: hold the dead-man to move there at %d %%\n", i + 1, poses_deg->size(), opt.percent);
    const std::string stopped = move_to(*s, *deadman, target, travel);
    if (!stopped.empty()) {
      std::printf("check-model stopped at pose %zu: %s\n", i + 1, stopped.c_str());
      return kExitFailed;
    }
    const auto at = query(*s, why);
    const auto pose = s->client->exchange(frame_of(line::FrameType::PoseRequest), line::FrameType::Pose);
    if (!at || !pose.frame || pose.frame->type != line::FrameType::Pose) {
      std::printf("check-model: no flange pose from the controller at pose %zu: %s\n", i + 1,
                  !at ? why.c_str()
                      : (pose.frame ? ("$E " + hex8(pose.frame->code)).c_str()
                                    : (pose.error + " (a robot program older than protocol v1.1 does not answer $P)").c_str()));
      return kExitFailed;
    }
    samples.push_back({at->q_controller, line::wire_to_pose(pose.frame->position_um, pose.frame->rotation_mdeg)});
  }
  const auto r = check_model(s->cfg.robot, link, opt.flange_frame, samples, {opt.tolerance_mm, opt.tolerance_deg});
  auto fix_json = [](const ParameterFix& f) {
    Json j;
    j["parameter"] = f.name;
    j["key"] = f.key;
    j["unit"] = f.unit;
    j["current"] = rounded(f.current, 4);
    j["suggested"] = rounded(f.suggested, 4);
    j["rms_after_mm"] = rounded(f.rms_after_mm, 4);
    j["equally_likely"] = f.equally_likely;
    return j;
  };
  if (opt.json) {
    Json doc;
    doc["poses"] = Json::array();
    for (std::size_t i = 0; i < r.poses.size(); ++i) {
      const auto& d = r.poses[i];
      doc["poses"].push_back({{"joints_controller_deg", Json::array()},
                              {"error_mm", {rounded(d.position_m.x() * 1e3, 4), rounded(d.position_m.y() * 1e3, 4),
                                            rounded(d.position_m.z() * 1e3, 4)}},
                              {"approach_deg", rounded(d.approach_deg, 4)},
                              {"rotation_deg", rounded(d.rotation_deg, 4)}});
      for (double q : samples[i].q_controller) doc["poses"].back()["joints_controller_deg"].push_back(rounded(q / kDeg, 3));
    }
    doc["rms_mm"] = rounded(r.rms_mm, 4);
    doc["max_position_mm"] = rounded(r.max_position_mm, 4);
    doc["max_rotation_deg"] = rounded(r.max_rotation_deg, 4);
    doc["within_tolerance"] = r.within_tolerance;
    doc["best_single"] = Json::array();
    for (const auto& f : r.best_single) doc["best_single"].push_back(fix_json(f));
    doc["combined"] = Json::array();
    for (const auto& f : r.combined) doc["combined"].push_back(fix_json(f));
    doc["rms_after_combined_mm"] = rounded(r.rms_after_combined_mm, 4);
    std::puts(vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("check-model: %zu poses, flange = model frame %d, tolerance %s mm / %s deg\n", samples.size(),
                opt.flange_frame, vf2::config::echo_number(opt.tolerance_mm).c_str(),
                vf2::config::echo_number(opt.tolerance_deg).c_str());
    for (std::size_t i = 0; i < r.poses.size(); ++i) {
      const auto& d = r.poses[i];
      std::printf("pose %zu: model - controller = (%.3f, %.3f, %.3f) mm, |%.3f| mm, approach %.3f deg, rotation %.3f deg\n",
                  i + 1, d.position_m.x() * 1e3, d.position_m.y() * 1e3, d.position_m.z() * 1e3, d.position_norm_m * 1e3,
                  d.approach_deg, d.rotation_deg);
    }
    std::printf("max position error %.3f mm, max rotation %.3f deg: %s\n", r.max_position_mm, r.max_rotation_deg,
                r.within_tolerance ? "the model matches the robot" : "the model does NOT match the robot");
    for (std::size_t i = 0; i < r.best_single.size(); ++i) {
      const auto& f = r.best_single[i];
      std::printf("%s: %s %s -> %s %s (%s) leaves %.3f mm\n", i == 0 ? "most likely" : "or", f.name.c_str(),
                  vf2::config::echo_number(rounded(f.current, 4)).c_str(),
                  vf2::config::echo_number(rounded(f.suggested, 4)).c_str(), f.unit.c_str(), f.key.c_str(), f.rms_after_mm);
      for (const auto& e : f.equally_likely) std::printf("  equally likely from these poses: %s\n", e.c_str());
    }
    if (!r.combined.empty()) {
      std::printf("together (%.3f mm left):", r.rms_after_combined_mm);
      for (const auto& f : r.combined)
        std::printf(" %s = %s %s;", f.key.c_str(), vf2::config::echo_number(rounded(f.suggested, 4)).c_str(), f.unit.c_str());
      std::printf("\n");
    }
  }
  return r.within_tolerance ? kExitOk : kExitFailed;
}

const Registrar reg([](CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<Options>();
  CLI::App* robot = app.add_subcommand("robot", "commission the robot link: ping, state, hold, override, jog, check-model");
  robot->require_subcommand(1);
  robot->add_option("--port", opt->port, "serial port of the robot controller (or a pty / socat link)")->required();
  robot->add_option("--baud", opt->baud, "line rate (default: [robot_link] baud of --config)");
  robot->add_option("--config", opt->config, "configuration file (default: the built-in one)");
  robot->add_flag("--json", opt->json, "machine-readable output");
  robot->add_option("--timeout-ms", opt->timeout_ms, "reply timeout (default: 1.5 x the wire time + response time + 25 ms)")
      ->check(CLI::Range(1.0, 10000.0));

  CLI::App* ping = robot->add_subcommand("ping", "state requests: measured cycle against the wire-time limit");
  ping->add_option("--count", opt->count, "number of requests")->check(CLI::Range(1, 100000));
  ping->callback([opt, &exit_code] { exit_code = run_ping(*opt); });
  robot->add_subcommand("state", "joints (controller and model) and status flags")->callback([opt, &exit_code] {
    exit_code = run_state(*opt);
  });
  robot->add_subcommand("hold", "stop and hold ($H)")->callback([opt, &exit_code] {
    exit_code = run_simple(*opt, frame_of(line::FrameType::Hold), "hold");
  });
  CLI::App* ovr = robot->add_subcommand("override", "set the speed override ($V)");
  ovr->add_option("percent", opt->percent, "1..100")->required()->check(CLI::Range(1, 100));
  ovr->callback([opt, &exit_code] {
    line::Frame v = frame_of(line::FrameType::Speed);
    v.speed_percent = opt->percent;
    exit_code = run_simple(*opt, v, "override");
  });
  auto motion_options = [opt](CLI::App* c) {
    c->add_option("--override-percent", opt->percent, "speed override while moving (1..25, default 10)")
        ->check(CLI::Range(1, 25));
    c->add_option("--deadman-ms", opt->deadman_ms, "the key counts as released after this long without a byte")
        ->check(CLI::Range(100, 5000));
    c->add_option("--deadman", opt->deadman, "key (a key held in the terminal, default) or falcon (a Falcon grip button)")
        ->check(CLI::IsMember({"key", "falcon"}));
    c->add_option("--falcon-device", opt->falcon_device, "the Falcon for --deadman falcon: usb, usb:SERIAL or mock[:OPTIONS]");
    c->add_option("--falcon-button", opt->falcon_button, "its grip button 1..4 (default 1)")->check(CLI::Range(1, 4));
  };
  CLI::App* jog = robot->add_subcommand("jog", "move one joint by a small step while a key is held");
  jog->add_option("--joint", opt->joint, "joint 1..6")->required();
  jog->add_option("--step-deg", opt->step_deg, "step in degrees (model convention), at most 5")->required();
  motion_options(jog);
  jog->callback([opt, &exit_code] { exit_code = run_jog(*opt); });
  CLI::App* check = robot->add_subcommand("check-model",
                                          "move to each pose (key held) and compare the model with the controller's pose");
  check->add_option("--poses", opt->poses_file, "file of poses, six joint angles (deg, model) per line; default: built-in");
  check->add_option("--tolerance-mm", opt->tolerance_mm, "position tolerance");
  check->add_option("--tolerance-deg", opt->tolerance_deg, "rotation tolerance");
  check->add_option("--flange-frame", opt->flange_frame, "model frame of the controller's flange (thesis model: 10)");
  motion_options(check);
  check->callback([opt, &exit_code] { exit_code = run_check_model(*opt); });

  // `vf2ctl link-test` (a top-level command of its own: the first thing to run on a new cable).
  auto lt = std::make_shared<Options>();
  CLI::App* link_test = app.add_subcommand("link-test", "robot link: N closed-loop exchanges against the wire-time limit");
  link_test->add_option("--port", lt->port, "serial port of the robot controller (or a pty / socat link)")->required();
  link_test->add_option("--baud", lt->baud, "line rate (default: [robot_link] baud of --config)");
  link_test->add_option("--config", lt->config, "configuration file (default: the built-in one)");
  link_test->add_option("--count", lt->count, "number of exchanges (default 200)")->check(CLI::Range(1, 1000000));
  link_test->add_option("--timeout-ms", lt->timeout_ms, "give up on one reply after this long (default: derived)")
      ->check(CLI::Range(1.0, 10000.0));
  link_test->add_flag("--json", lt->json, "machine-readable output");
  lt->count = 200;
  link_test->callback([lt, &exit_code] { exit_code = run_link_test(*lt); });
});

}  // namespace
}  // namespace vf2ctl
