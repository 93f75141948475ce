#include "vf2/config/robot_link_config.hpp"

#include <array>
#include <string>
#include <vector>

#include "vf2/config/reader.hpp"

namespace vf2::config {

namespace {
constexpr std::array<std::int64_t, 5> kStandardBauds{9'600, 19'200, 38'400, 57'600, 115'200};
}

double wire_time_s(std::uint32_t bytes, std::uint32_t baud) {
  return baud == 0 ? 0.0 : static_cast<double>(bytes) * 10.0 / static_cast<double>(baud);
}

double effective_reply_timeout_s(const RobotLinkConfig& c) {
  if (c.reply_timeout_s > 0.0) return c.reply_timeout_s;
  return 1.5 * (wire_time_s(kClosedLoopExchangeBytes, c.baud) + c.response_time_s) + 0.005;
}

RobotLinkConfig read_robot_link(Section& s) {
  RobotLinkConfig c;
  c.port = s.string({"port", "", "serial port of the robot controller's RS-232C line (e.g. /dev/ttyUSB0, "
                                 "/dev/serial/by-id/..., or a socat/pty link)"},
                    c.port);
  if (c.port.empty()) s.error("port", "must name a serial device", "\"\"");
  c.backend = static_cast<SerialBackend>(
      s.choice({"backend", "", "serial backend: auto picks termios for pseudo-terminals, libserialport otherwise"},
               {"auto", "libserialport", "termios"}, 0));

  const std::int64_t baud = s.integer({"baud", "bit/s", "line rate, 8N1, no flow control; RC5 option boards "
                                                        "support at most 38400"},
                                      c.baud, Range{9'600, 115'200});
  bool standard = false;
  for (auto b : kStandardBauds) standard = standard || b == baud;
  if (!standard)
    s.error("baud", "not a standard rate; allowed: 9600 | 19200 | 38400 | 57600 | 115200", std::to_string(baud));
  else
    c.baud = static_cast<std::uint32_t>(baud);

  c.mode = s.choice({"mode", "", "open_loop streams $J at the period; closed_loop waits for the measured joints "
                                 "after every command (thesis 4.5.3)"},
                    {"open_loop", "closed_loop"}, 1) == 0
               ? RobotLinkMode::OpenLoop
               : RobotLinkMode::ClosedLoop;
  c.period_s = 1e-3 * s.number({"period_ms", "ms", "open loop: command period; closed loop: minimum cycle"},
                               c.period_s * 1e3, Range{1.0, 1000.0});
  c.response_time_s = 1e-3 * s.number({"response_time_ms", "ms", "robot controller response time (thesis: 2.7)"},
                                      c.response_time_s * 1e3, Range{0.0, 100.0});
  c.reply_timeout_s = 1e-3 * s.number({"reply_timeout_ms", "ms", "wait for $S; 0 = 1.5 x (wire time + response "
                                                                  "time) + 5 ms"},
                                      0.0, Range{0.0, 5000.0});
  c.silence_timeout_s = 1e-3 * s.number({"silence_timeout_ms", "ms", "no valid frame this long: unhealthy, hold"},
                                        c.silence_timeout_s * 1e3, Range{1.0, 60'000.0});
  c.heartbeat_period_s = 1e-3 * s.number({"heartbeat_ms", "ms", "open loop: state request period for link "
                                                                "supervision; 0 = none"},
                                         c.heartbeat_period_s * 1e3, Range{0.0, 10'000.0});
  c.speed_override = 1e-2 * s.number({"speed_override_percent", "%", "robot speed override sent with $V"},
                                     c.speed_override * 1e2, Range{1.0, 100.0});
  c.reconnect_interval_s = 1e-3 * s.number({"reconnect_interval_ms", "ms", "retry period for a lost port"},
                                           c.reconnect_interval_s * 1e3, Range{10.0, 60'000.0});

  constexpr double kPi = 3.14159265358979323846;
  const std::vector<double> zero_deg =
      s.numbers({"joint_zero_deg", "deg", "the controller's joint reading when the model's joint J1-J6 is at 0 "
                                          "(q_controller = zero + sign * q_model; see vf2ctl robot check-model)"},
                6, std::vector<double>(6, 0.0), Range{-180.0, 180.0});
  const std::vector<double> sign =
      s.numbers({"joint_sign", "", "+1 when the controller counts joint J1-J6 in the model's direction, -1 when "
                                   "opposite"},
                6, std::vector<double>(6, 1.0), Range{-1.0, 1.0});
  for (std::size_t j = 0; j < 6 && j < zero_deg.size() && j < sign.size(); ++j) {
    c.joint_zero_rad[j] = zero_deg[j] * kPi / 180.0;
    if (sign[j] == 1.0 || sign[j] == -1.0)
      c.joint_sign[j] = sign[j];
    else
      s.error("joint_sign", "J" + std::to_string(j + 1) + " must be 1 or -1", format_number(sign[j]));
  }

  // Cross-checks: timing the line cannot meet.
  const double exchange_s = wire_time_s(kClosedLoopExchangeBytes, c.baud) + c.response_time_s;
  const double command_s = wire_time_s(kJointCommandBytes, c.baud);
  if (c.mode == RobotLinkMode::OpenLoop && c.period_s < command_s)
    s.error("period_ms",
            "shorter than the wire time of one $J (" + format_number(command_s * 1e3) + " ms at " +
                std::to_string(c.baud) + " baud): commands would pile up in the output buffer",
            format_number(c.period_s * 1e3));
  if (c.reply_timeout_s > 0.0 && c.reply_timeout_s < exchange_s)
    s.error("reply_timeout_ms",
            "shorter than one exchange ($J + $Q + $S wire time + response time = " + format_number(exchange_s * 1e3) +
                " ms at " + std::to_string(c.baud) + " baud): every reply would time out",
            format_number(c.reply_timeout_s * 1e3));
  const double needed_s = c.mode == RobotLinkMode::ClosedLoop ? effective_reply_timeout_s(c)
                                                              : c.heartbeat_period_s + effective_reply_timeout_s(c);
  if (c.silence_timeout_s <= needed_s && !(c.mode == RobotLinkMode::OpenLoop && c.heartbeat_period_s == 0.0))
    s.error("silence_timeout_ms",
            "must exceed " + std::string(c.mode == RobotLinkMode::ClosedLoop ? "the reply timeout"
                                                                           : "heartbeat + reply timeout") +
                " (" + format_number(needed_s * 1e3) + " ms), or a healthy link would be reported silent",
            format_number(c.silence_timeout_s * 1e3));
  if (c.mode == RobotLinkMode::OpenLoop && c.heartbeat_period_s == 0.0)
    s.warning("heartbeat_ms", "open loop without heartbeat: a silent or unplugged robot cannot be detected by the "
                              "host; only the robot program's watchdog will hold it",
              "0");
  s.finish();
  return c;
}

}  // namespace vf2::config
