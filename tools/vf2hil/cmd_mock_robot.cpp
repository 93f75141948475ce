// vf2hil mock-robot --link PATH: the mock DENSO controller (MockDenso, line protocol v1.1) on a
// pseudo-terminal, in real time, until SIGINT/SIGTERM or --seconds — so that vf2ctl robot, vf2d and a
// technician's own tools can be tried against it over the same serial path as the real controller
// (PATH is a symlink to the pty's slave side, as `socat pty,link=PATH` would make).
// Its "true robot" can differ from the host's model (--true-frame-b, --true-frame-alpha, --true-joint-offset),
// so that `vf2ctl robot check-model` can be shown to find a wrong frame height or a wrong joint zero.
// On exit it prints what crossed the line (JSON) on stdout, with how the arm moved: the largest joint excursion
// from where it started, when it first moved, and its peak joint speed (over 50 ms windows) beside the speed
// the received override allows (the joint speeds at 100 % × the override).
#include <poll.h>
#include <pty.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "hil_commands.hpp"
#include "vf2/drivers/serial/termios_stream.hpp"
#include "vf2/mocks/mock_denso.hpp"
#include "vf2/tools/json_out.hpp"
#include "vf2/tools/steady_ns.hpp"

namespace vf2hil {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using vf2::tools::steady_ns;

struct Options {
  std::string link;
  std::uint32_t baud = 38'400;
  double seconds = 0.0;  // 0 = until a signal
  double max_speed_deg_s = 0.0;  // 0 = the mock's defaults
  std::vector<std::string> frame_b_mm;       // "FRAME=MM": b of that frame of the true robot
  std::vector<std::string> frame_alpha_deg;  // "FRAME=DEG": alpha
  std::vector<std::string> joint_offset_deg;  // "JOINT=DEG": added to the offset of the frame slot it drives
  bool v1 = false;
};

// "N=VALUE" → (N, VALUE); nullopt (and a message) otherwise.
std::optional<std::pair<int, double>> parse_assignment(const std::string& flag, const std::string& text) {
  const auto eq = text.find('=');
  try {
    std::size_t used_key = 0, used_value = 0;
    if (eq == std::string::npos) throw std::invalid_argument("no '='");
    const int key = std::stoi(text.substr(0, eq), &used_key);
    const double value = std::stod(text.substr(eq + 1), &used_value);
    if (used_key != eq || used_value != text.size() - eq - 1) throw std::invalid_argument("trailing text");
    return std::pair{key, value};
  } catch (const std::exception&) {
    std::fprintf(stderr, "vf2hil mock-robot: %s '%s': expected N=VALUE (e.g. 2=195)\n", flag.c_str(), text.c_str());
    return std::nullopt;
  }
}

int run(const Options& opt) {
  vf2::mocks::MockDensoConfig cfg;
  cfg.baud = opt.baud;
  if (opt.max_speed_deg_s > 0.0)
    for (double& v : cfg.max_speed) v = opt.max_speed_deg_s * vf2::kDegToRad;
  cfg.answers_pose_requests = !opt.v1;
  vf2::RobotModel& truth = cfg.true_model;
  std::map<int, double> frame_b_mm, frame_alpha_deg, joint_offset_deg;
  for (const auto& [texts, flag, into] :
       {std::tuple{&opt.frame_b_mm, "--true-frame-b", &frame_b_mm}, std::tuple{&opt.frame_alpha_deg, "--true-frame-alpha", &frame_alpha_deg},
        std::tuple{&opt.joint_offset_deg, "--true-joint-offset", &joint_offset_deg}})
    for (const std::string& t : *texts) {
      const auto kv = parse_assignment(flag, t);
      if (!kv) return 2;
      (*into)[kv->first] = kv->second;
    }
  for (const auto& [frame, mm] : frame_b_mm) {
    if (frame < 1 || frame > truth.frame_count) {
      std::fprintf(stderr, "vf2hil mock-robot: --true-frame-b %d: no such frame (1..%d)\n", frame, truth.frame_count);
      return 2;
    }
    truth.frames[static_cast<std::size_t>(frame - 1)].b = mm * 1e-3;
  }
  for (const auto& [frame, deg] : frame_alpha_deg) {
    if (frame < 1 || frame > truth.frame_count) {
      std::fprintf(stderr, "vf2hil mock-robot: --true-frame-alpha %d: no such frame (1..%d)\n", frame, truth.frame_count);
      return 2;
    }
    truth.frames[static_cast<std::size_t>(frame - 1)].alpha = deg * vf2::kDegToRad;
  }
  for (const auto& [joint, deg] : joint_offset_deg) {
    if (joint < 1 || joint > 6) {
      std::fprintf(stderr, "vf2hil mock-robot: --true-joint-offset %d: joints are 1..6\n", joint);
      return 2;
    }
    vf2::FrameSpec& f = truth.frames[static_cast<std::size_t>(truth.joint_frame[static_cast<std::size_t>(joint - 1)] - 1)];
    (f.slot == vf2::JointSlot::Theta ? f.theta : f.alpha) += deg * vf2::kDegToRad;
  }

  termios raw{};
  ::cfmakeraw(&raw);
  int master = -1, slave = -1;
  char name[128] = {};
  if (::openpty(&master, &slave, name, &raw, nullptr) != 0) {
    std::perror("vf2hil mock-robot: openpty");
    return 1;
  }
  struct stat st {};
  if (::lstat(opt.link.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode)) {
      std::fprintf(stderr, "vf2hil mock-robot: %s exists and is not a symlink: not replaced\n", opt.link.c_str());
      return 1;
    }
    ::unlink(opt.link.c_str());
  }
  if (::symlink(name, opt.link.c_str()) != 0) {
    std::perror("vf2hil mock-robot: symlink");
    return 1;
  }
  auto stream = vf2::drivers::serial::TermiosStream::adopt(master, "pty master");
  vf2::mocks::MockDenso mock(*stream, cfg);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "mock robot on %s (%s), %u baud, protocol %s\n", opt.link.c_str(), name, opt.baud,
               opt.v1 ? "v1 (no $P)" : "v1.1");
  std::fflush(stderr);
  const vf2::hal::Nanoseconds start = steady_ns();
  const vf2::hal::ArmJoints q_start = mock.q();
  double moved_max = 0.0;        // rad, the largest |q - q_start| of any joint
  double peak_speed = 0.0;       // rad/s, the largest joint speed over a 50 ms window
  double peak_speed_allowed = 0.0;  // rad/s, that joint's max speed × the override in force then
  int peak_joint = -1;
  double first_motion_s = -1.0;  // s after start: the first time a joint was 0.01° from where it started
  vf2::hal::ArmJoints q_window = mock.q();
  vf2::hal::Nanoseconds window_start = start;
  while (!g_stop.load()) {
    pollfd p{master, POLLIN, 0};
    const timespec wait{0, 100'000};
    (void)::ppoll(&p, 1, &wait, nullptr);
    const auto now = steady_ns();
    mock.step(now);
    const vf2::hal::ArmJoints& q = mock.q();
    for (std::size_t j = 0; j < q.size(); ++j) {
      const double d = std::abs(q[j] - q_start[j]);
      moved_max = std::max(moved_max, d);
      if (first_motion_s < 0.0 && d > 0.01 * vf2::kDegToRad) first_motion_s = static_cast<double>(now - start) * 1e-9;
    }
    if (now - window_start >= 50'000'000) {
      const double dt = static_cast<double>(now - window_start) * 1e-9;
      for (std::size_t j = 0; j < q.size(); ++j) {
        const double v = std::abs(q[j] - q_window[j]) / dt;
        if (v > peak_speed) {
          peak_speed = v;
          peak_joint = static_cast<int>(j);
          peak_speed_allowed = cfg.max_speed[j] * mock.speed_override();
        }
      }
      q_window = q;
      window_start = now;
    }
    if (opt.seconds > 0.0 && static_cast<double>(now - start) * 1e-9 > opt.seconds) break;
  }
  ::unlink(opt.link.c_str());
  ::close(slave);
  const auto& s = mock.stats();
  vf2::tools::Json doc;
  doc["frames_received"] = s.frames_received;
  doc["parse_errors"] = s.parse_errors;
  doc["joint_commands"] = s.joint_commands;
  doc["queries"] = s.queries;
  doc["holds"] = s.holds;
  doc["speed_changes"] = s.speed_changes;
  doc["pose_requests"] = s.pose_requests;
  doc["rejected_targets"] = s.rejected_targets;
  doc["watchdog_holds"] = s.watchdog_holds;
  doc["buffer_overwrites"] = s.buffer_overwrites;
  doc["holding"] = mock.holding();
  doc["override_percent"] = vf2::tools::rounded(mock.speed_override() * 100.0, 3);
  vf2::tools::Json q = vf2::tools::Json::array();
  for (double v : mock.q()) q.push_back(vf2::tools::rounded(v / vf2::kDegToRad, 3));
  doc["joints_deg"] = q;
  doc["moved_deg_max"] = vf2::tools::rounded(moved_max / vf2::kDegToRad, 3);
  if (first_motion_s >= 0.0) doc["first_motion_s"] = vf2::tools::rounded(first_motion_s, 3);
  else doc["first_motion_s"] = nullptr;  // never moved: not measured, not 0
  doc["peak_joint_speed_deg_s"] = vf2::tools::rounded(peak_speed / vf2::kDegToRad, 3);
  if (peak_joint >= 0) {
    doc["peak_joint"] = peak_joint + 1;
    doc["peak_joint_speed_allowed_deg_s"] = vf2::tools::rounded(peak_speed_allowed / vf2::kDegToRad, 3);
  } else {
    doc["peak_joint"] = nullptr;
    doc["peak_joint_speed_allowed_deg_s"] = nullptr;
  }
  std::puts(vf2::tools::json_text(doc).c_str());
  return 0;
}

const Registrar reg([](CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("mock-robot", "the mock DENSO controller on a pty (real time), for vf2ctl robot");
  c->add_option("--link", opt->link, "symlink to create for the pty's slave side (give it as --port)")->required();
  c->add_option("--baud", opt->baud, "the line rate the mock paces both directions at");
  c->add_option("--seconds", opt->seconds, "stop after this long (default: at SIGINT/SIGTERM)");
  c->add_option("--max-speed-deg-s", opt->max_speed_deg_s, "every joint's speed at 100 % override (default: the mock's)");
  c->add_option("--true-frame-b", opt->frame_b_mm, "FRAME=MM: the true robot's b of that frame (repeatable)");
  c->add_option("--true-frame-alpha", opt->frame_alpha_deg, "FRAME=DEG: the true robot's alpha of that frame");
  c->add_option("--true-joint-offset", opt->joint_offset_deg,
                "JOINT=DEG: added to the true robot's zero of that joint (the controller counts from elsewhere)");
  c->add_flag("--v1", opt->v1, "behave as a v1 robot program (no answer to $P)");
  c->callback([opt, &exit_code] { exit_code = run(*opt); });
});

}  // namespace
}  // namespace vf2hil
