#include "vf2/config/system_config.hpp"

#include <cctype>

namespace vf2::config {

SafetyConfig read_safety(Section& s) {
  SafetyConfig c;
  c.supervisor.stop_timeout_s =
      s.number({"stop_timeout_s", "s", "category-1 stop (supervisor Stopping): drive enable drops after this even "
                                       "if the arm is not yet at rest; must not exceed safety_io.category1_stop_ms"},
               c.supervisor.stop_timeout_s, Range{0.05, 10.0});
  c.overrun_budget_per_s =
      s.integer({"overrun_budget_per_s", "1/s", "control-tick deadline overruns tolerated within one second; one "
                                                "more latches Fault"},
                c.overrun_budget_per_s, Range{0, 1000});
  s.finish();
  return c;
}

BoardConfig read_board(Section& s) {
  BoardConfig c;
  const std::size_t k = s.choice({"name", "", "which board runs this configuration: sim (simulated devices, "
                                              "unsigned bundles warned) or bridge_pc (site PC, signatures required)"},
                                 {"sim", "bridge_pc"}, 0);
  c.kind = k == 0 ? BoardKind::Sim : BoardKind::BridgePc;
  s.finish();
  return c;
}

TelemetryConfig read_telemetry(Section& s) {
  TelemetryConfig c;
  c.csv_path = s.string({"csv", "", "CSV log of every telemetry record (\"\" = none)"}, c.csv_path);
  c.ring_capacity = s.integer({"ring_capacity", "records", "capacity of the control loop's telemetry ring (a power "
                                                         "of two); full → records are dropped and counted"},
                              c.ring_capacity, Range{16, 1 << 24});
  if (c.ring_capacity > 0 && (c.ring_capacity & (c.ring_capacity - 1)) != 0)
    s.error("ring_capacity", "must be a power of two (16 .. 16777216)", std::to_string(c.ring_capacity));
  c.dir = s.string({"dir", "", "bridge_pc: where the session folders go (rotating telemetry segments, vf2d.log, summary.json)"},
                   c.dir);
  c.segment_mib = s.integer({"segment_mib", "MiB", "bridge_pc: a telemetry segment is written whole (atomically) once it "
                                                  "holds this much; a power cut loses at most the segment being filled"},
                            c.segment_mib, Range{1, 1024});
  c.total_mib = s.integer({"total_mib", "MiB", "bridge_pc: all telemetry segments under dir together (every session); the "
                                              "oldest are deleted first"},
                          c.total_mib, Range{1, 1 << 20});
  if (c.total_mib < c.segment_mib)
    s.error("total_mib", "must hold at least one segment (segment_mib = " + std::to_string(c.segment_mib) + ")",
            std::to_string(c.total_mib));
  s.finish();
  return c;
}

ViewerConfig read_viewer(Section& s) {
  ViewerConfig c;
  c.port = s.integer({"port", "", "TCP port of the operator's page and the Foxglove WebSocket protocol v1 (0 = no viewer)"},
                     c.port, Range{0, 65535});
  c.bind = s.string({"bind", "", "address the viewer listens on; any but loopback (127.0.0.1, ::1) needs a token"}, c.bind);
  c.token = s.string({"token", "", "token a viewer must present (?token= in the URL or Authorization: Bearer); \"\" = none"}, c.token);
  c.rate_hz = s.number({"rate_hz", "Hz", "viewer messages per second per client (the map is sent on subscription and swap)"},
                       c.rate_hz, Range{1.0, 1000.0});
  c.cpu = s.integer({"cpu", "", "CPU the viewer's and the MCAP recorder's threads are pinned to, away from the control thread's (-1 = not pinned)"},
                    c.cpu, Range{-1, 1023});
  static const std::vector<std::string_view> kCompressions{"zstd", "none"};
  c.record_compression = std::string(kCompressions[s.choice({"record_compression", "", "compression of the MCAP recording's chunks (vf2d --record)"},
                                                            kCompressions, std::size_t{0})]);
  const bool loopback = c.bind == "127.0.0.1" || c.bind == "::1" || c.bind == "localhost" || c.bind.rfind("127.", 0) == 0;
  if (!loopback && c.token.empty())
    s.error("bind", "a viewer beyond loopback needs [viewer] token (it is read-only, but shows the site)", "\"" + c.bind + "\"");
  s.finish();
  return c;
}

MapFileConfig read_map_file_keys(Section& s) {
  MapFileConfig c;
  c.file = s.string({"file", "", "the vf2 map file (vf2map import/gen); \"\" = none named"}, c.file);
  c.hash = s.string({"hash", "", "the map's content hash, \"blake2b-256:<64 hex>\" as printed by `vf2map info`; the "
                                 "daemon refuses a map whose hash differs (\"\" = not pinned)"},
                    c.hash);
  if (!c.hash.empty()) {
    constexpr std::string_view prefix = "blake2b-256:";
    bool ok = c.hash.size() == prefix.size() + 64 && c.hash.compare(0, prefix.size(), prefix) == 0;
    for (std::size_t i = prefix.size(); ok && i < c.hash.size(); ++i)
      ok = std::isxdigit(static_cast<unsigned char>(c.hash[i])) != 0 &&
           !std::isupper(static_cast<unsigned char>(c.hash[i]));
    if (!ok) s.error("hash", "must be \"blake2b-256:<64 lower-case hex digits>\" (vf2map info prints it)", "\"" + c.hash + "\"");
  }
  return c;
}

const char* board_name(BoardKind k) { return k == BoardKind::BridgePc ? "bridge_pc" : "sim"; }

}  // namespace vf2::config
