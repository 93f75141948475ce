// vf2hil mock-falcon [options] CMD…: the mock Novint Falcon (MockFalcon) in real time, on a socketpair whose
// other end CMD inherits as descriptor 3 (--fd N: as N). The socketpair carries the Falcon's FTDI byte stream
// and the FTDI controls in the format of drivers/falcon/fd_ftdi_link.hpp — what the libftdi1 link carries over
// USB — so vf2d's bridge_pc board (`[falcon] device = "fd:N"`) runs its own driver against it: the firmware
// upload with its echo check, homing, the 1 kHz runtime packets. The mock's side replays the controls on an
// in-memory FtdiWire in order, so each byte keeps the baud rate the host had set when it wrote it.
// The technician's hands: --home-at (pull the grip out past the index marks and back), --press (buttons),
// --move (the grip moved in a straight line, e.g. the operator's first gentle motion).
// Returns CMD's exit code; the counts of what crossed the wire go to stderr at the end, with the forces the
// host's motor commands put on the grip (their peak, and when the first non-zero one arrived).
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "exec_with_socketpair.hpp"
#include "hil_commands.hpp"
#include "vf2/drivers/falcon/fd_ftdi_link.hpp"
#include "vf2/hal/falcon_protocol.hpp"
#include "vf2/mocks/mock_falcon.hpp"
#include "vf2/tools/steady_ns.hpp"

namespace vf2hil {
namespace {

using vf2::hal::Nanoseconds;
using vf2::drivers::falcon::FdFtdiKind;
using vf2::tools::steady_ns;

struct Press {
  unsigned bits = 0;
  double from_s = 0, to_s = 0;
};

// The grip moved in a straight line from wherever it is at T0 to (X, Y, Z) mm at T1, then held there.
struct Move {
  vf2::Vec3 to{};
  double from_s = 0, to_s = 0;
};

bool parse_move(const std::string& text, Move& m) {
  // X,Y,Z@T0-T1 (mm, device frame; seconds)
  const auto at = text.find('@');
  const auto dash = text.find('-', at == std::string::npos ? 0 : at + 1);
  if (at == std::string::npos || dash == std::string::npos) return false;
  try {
    std::stringstream xyz(text.substr(0, at));
    double v[3];
    for (double& c : v) {
      std::string part;
      if (!std::getline(xyz, part, ',')) return false;
      std::size_t used = 0;
      c = std::stod(part, &used);
      if (used != part.size()) return false;
    }
    m.to = vf2::Vec3(v[0] * 1e-3, v[1] * 1e-3, v[2] * 1e-3);
    m.from_s = std::stod(text.substr(at + 1, dash - at - 1));
    m.to_s = std::stod(text.substr(dash + 1));
  } catch (const std::exception&) {
    return false;
  }
  return m.from_s >= 0 && m.from_s < m.to_s;
}

struct Options {
  std::vector<std::string> exec;
  int fd = 3;
  std::string image;        // the firmware image the bootloader expects
  bool running = false;     // the firmware already runs (no upload needed)
  double home_at_s = -1.0;  // the technician's homing motion from this time
  std::vector<std::string> presses;
  std::vector<std::string> moves;
  std::vector<double> grip_mm{0.0, 0.0, 0.0};
};

bool parse_press(const std::string& text, Press& p) {
  // BITS@T0-T1
  const auto at = text.find('@');
  const auto dash = text.find('-', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || dash == std::string::npos) return false;
  try {
    p.bits = static_cast<unsigned>(std::stoul(text.substr(0, at)));
    p.from_s = std::stod(text.substr(at + 1, dash - at - 1));
    p.to_s = std::stod(text.substr(dash + 1));
  } catch (const std::exception&) {
    return false;
  }
  return p.bits >= 1 && p.bits <= 15 && p.from_s >= 0 && p.from_s <= p.to_s;
}

int run(const Options& opt) {
  std::vector<Press> presses;
  for (const auto& t : opt.presses) {
    Press p;
    if (!parse_press(t, p)) {
      std::fprintf(stderr, "vf2hil mock-falcon: --press '%s': expected BITS@T0-T1 (bits 1..15, seconds, T0 <= T1)\n", t.c_str());
      return 2;
    }
    presses.push_back(p);
  }
  std::vector<Move> moves;
  for (const auto& t : opt.moves) {
    Move m;
    if (!parse_move(t, m) || (!moves.empty() && m.from_s < moves.back().to_s)) {
      std::fprintf(stderr, "vf2hil mock-falcon: --move '%s': expected X,Y,Z@T0-T1 (mm; seconds, T0 < T1, after the move before)\n",
                   t.c_str());
      return 2;
    }
    moves.push_back(m);
  }
  vf2::mocks::MockFalconConfig cfg;
  if (!opt.image.empty()) {
    std::ifstream in(opt.image, std::ios::binary);
    cfg.firmware.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in.good() && cfg.firmware.empty()) {
      std::fprintf(stderr, "vf2hil mock-falcon: --image %s: cannot read it (or it is empty)\n", opt.image.c_str());
      return 2;
    }
  } else if (!opt.running) {
    std::fprintf(stderr, "vf2hil mock-falcon: give --image PATH (the image the bootloader expects) or --running\n");
    return 2;
  }
  if (cfg.firmware.empty()) cfg.firmware.assign(16, 0x55);  // --running: never uploaded, but MockFalcon needs one
  cfg.firmware_running = opt.running;
  const vf2::Vec3 grip(opt.grip_mm[0] * 1e-3, opt.grip_mm[1] * 1e-3, opt.grip_mm[2] * 1e-3);
  cfg.grip_position_m = grip;

  const Spawned spawned = exec_with_socketpair(opt.exec, opt.fd, "vf2hil mock-falcon");
  if (spawned.pid < 0) return opt.exec.empty() ? 2 : 1;
  const int sock = spawned.mock_fd;

  vf2::hal::FtdiWire wire;
  vf2::mocks::MockFalcon mock(wire, cfg);
  vf2::hal::FtdiMemoryLink host(wire);  // the chip's host side, replayed from the socket
  (void)host.open();
  const Nanoseconds start = steady_ns();
  double home_back_at = -1.0;
  // The homing motion (as vf2ctl's mock): out to (0, 0, 35) mm past the index marks in 0.2 s, held until every
  // motor reports homed, back in 0.2 s — held rather than timed, so a stalled process cannot miss the marks.
  // The operator's moves, each from where the one before ended (the first from --grip-mm).
  auto moved_grip = [&](double t) -> vf2::Vec3 {
    vf2::Vec3 p = grip;
    for (const Move& m : moves) {
      if (t < m.from_s) break;
      const double frac = std::min(1.0, (t - m.from_s) / (m.to_s - m.from_s));
      p = (1.0 - frac) * p + frac * m.to;
    }
    return p;
  };
  auto grip_at = [&](double t) -> vf2::Vec3 {
    if (opt.home_at_s < 0.0 || t < opt.home_at_s) return moved_grip(t);
    const vf2::Vec3 out(0.0, 0.0, 0.035);
    if (home_back_at < 0.0) {
      if (mock.homed_mask() == vf2::hal::falcon::kAllMotorsHomed && t >= opt.home_at_s + 0.2) home_back_at = t;
      const double frac = std::min(1.0, (t - opt.home_at_s) / 0.2);
      return (1.0 - frac) * grip + frac * out;
    }
    const double frac = std::max(0.0, 1.0 - (t - home_back_at) / 0.2);
    return (1.0 - frac) * moved_grip(t) + frac * out;
  };
  double peak_force = 0.0;  // N, the largest force the host's motor commands put on the grip
  std::array<std::uint8_t, vf2::drivers::falcon::kFdFtdiMaxMessage> buf{};
  std::uint64_t bad_messages = 0;
  bool peer_open = true;
  int status = 0;
  while (true) {
    if (::waitpid(spawned.pid, &status, WNOHANG) == spawned.pid) break;
    // Wake on the host's next message (at most 1 ms later to move the grip and release delayed bytes).
    pollfd p{sock, POLLIN, 0};
    if (peer_open) (void)::poll(&p, 1, 1);
    else ::usleep(1000);
    for (int i = 0; peer_open && i < 256; ++i) {
      const ssize_t got = ::recv(sock, buf.data(), buf.size(), MSG_DONTWAIT);
      if (got == 0) peer_open = false;  // the command closed its end (or exited): keep waiting for its exit
      if (got <= 0) break;
      vf2::drivers::falcon::FdFtdiMessage m;
      const char* why = "";
      if (!vf2::drivers::falcon::decode_fd_ftdi(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(got)), m, why)) {
        if (bad_messages++ == 0) std::fprintf(stderr, "vf2hil mock-falcon: a message from the host refused: %s\n", why);
        continue;
      }
      vf2::drivers::falcon::replay_fd_ftdi(m, host);
    }
    const Nanoseconds now = steady_ns() - start;
    const double t = static_cast<double>(now) * 1e-9;
    unsigned bits = 0;
    for (const auto& pr : presses)
      if (t >= pr.from_s && t <= pr.to_s) bits |= pr.bits;
    mock.set_buttons(static_cast<std::uint8_t>(bits));
    (void)mock.set_grip_position(grip_at(t));
    mock.step(now);
    peak_force = std::max(peak_force, mock.cartesian_force().norm());
    // The device's bytes to the host, one datagram per read (at most the wire's capacity).
    for (int i = 0; peer_open && i < 8; ++i) {
      const auto r = host.read(std::span<std::uint8_t>(buf.data() + 1, vf2::drivers::falcon::kFdFtdiMaxData));
      if (r.bytes == 0) break;
      buf[0] = static_cast<std::uint8_t>(FdFtdiKind::Data);
      if (::send(sock, buf.data(), r.bytes + 1, MSG_NOSIGNAL) < 0) peer_open = false;
    }
  }
  std::fprintf(stderr, "vf2hil mock-falcon: %llu runtime packets from the host, %llu bad, %llu uploads, homed mask %u, %llu refused messages\n",
               static_cast<unsigned long long>(mock.host_packets()), static_cast<unsigned long long>(mock.bad_host_packets()),
               static_cast<unsigned long long>(mock.uploads_completed()), static_cast<unsigned>(mock.homed_mask()),
               static_cast<unsigned long long>(bad_messages));
  const auto first_force = mock.wire_force().first_edge_to(true, 0);
  if (first_force.at == vf2::mocks::WireSignal::kNever)
    std::fprintf(stderr, "vf2hil mock-falcon: force: no non-zero force command received (peak 0 N)\n");
  else
    std::fprintf(stderr, "vf2hil mock-falcon: force: first non-zero force command at %.3f s, peak %.3f N on the grip\n",
                 static_cast<double>(first_force.at) * 1e-9, peak_force);
  ::close(sock);
  return exit_code_of(status);
}

const Registrar reg([](CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("mock-falcon",
                                   "the mock Novint Falcon (real time) on a socketpair given to a command as fd 3 (--fd N)");
  c->add_option("--fd", opt->fd, "the command gets the Falcon as this descriptor (default 3; vf2d: [falcon] device = \"fd:N\")")
      ->check(CLI::Range(3, 1023));
  c->add_option("--image", opt->image, "the firmware image the bootloader expects (vf2d uploads [falcon] firmware_path)");
  c->add_flag("--running", opt->running, "the firmware already runs (as after an earlier load, power kept)");
  c->add_option("--home-at", opt->home_at_s, "seconds after start: pull the grip out past the index marks and back");
  c->add_option("--press", opt->presses, "hold grip buttons BITS (1..15) from T0 to T1 s: BITS@T0-T1 (repeatable)")
      ->allow_extra_args(false);  // one value per --press: the command that follows is not taken as more presses
  c->add_option("--grip-mm", opt->grip_mm, "the grip's position, device frame, mm")->expected(3);
  c->add_option("--move", opt->moves, "move the grip in a straight line to X,Y,Z mm (device frame) from T0 to T1 s: X,Y,Z@T0-T1 (repeatable, in order; a negative X as --move=-20,0,0@T0-T1)")
      ->allow_extra_args(false);
  c->prefix_command();
  c->footer("The first argument that is not an option starts the command to run; it gets the Falcon as fd 3 (--fd N).");
  c->callback([c, opt, &exit_code] {
    opt->exec = c->remaining();
    exit_code = run(*opt);
  });
});

}  // namespace
}  // namespace vf2hil
