#pragma once
// [safety], [board], [telemetry] and the [map] file/hash keys: the small sections of the aggregate
// configuration that belong to no single driver. Plain data in SI units.
#include <cstdint>
#include <string>

#include "vf2/config/reader.hpp"
#include "vf2/core/supervisor.hpp"

namespace vf2::config {

// [safety]: the supervisor (core/include/vf2/core/supervisor.hpp).
struct SafetyConfig {
  SupervisorConfig supervisor{};            // stop_timeout_s: category-1 stop ends after this
  std::int64_t overrun_budget_per_s = 5;    // control-tick overruns tolerated per second before Fault
};

enum class BoardKind : std::uint8_t {
  Sim,       // simulated devices; unsigned bundles are warned about, not refused
  BridgePc,  // the site control PC; signatures required
};

// [board]
struct BoardConfig {
  BoardKind kind = BoardKind::Sim;
};

// [telemetry]: the runtime's CSV log and its lock-free ring.
struct TelemetryConfig {
  std::string csv_path;                     // "" = no CSV log
  std::int64_t ring_capacity = 4096;        // records; a power of two
  // The bridge PC's rotating telemetry files (boards/common telemetry_files.hpp): one folder per session.
  std::string dir = "/var/lib/vf2/telemetry";
  std::int64_t segment_mib = 4;             // a segment is written whole once it holds this much
  std::int64_t total_mib = 2048;            // all sessions' segments under dir together; oldest deleted first
};

// [viewer]: the operator station (tools/viewer): the page and the Foxglove WebSocket protocol on one port.
// vf2d's --view-port / --view-bind / --view-token / --view-rate / --view-cpu / --record-compression
// override these.
struct ViewerConfig {
  std::int64_t port = 0;             // TCP port; 0 = no viewer
  std::string bind = "127.0.0.1";    // any address other than loopback needs a token
  std::string token;                 // "" = none (loopback only)
  double rate_hz = 30.0;             // messages per second per client
  std::int64_t cpu = -1;             // the viewer's and the recorder's threads on this CPU; -1 = not pinned
  std::string record_compression = "zstd";  // MCAP chunks: "zstd" or "none"
};

// [map] file and hash: which map the configuration was validated against (the field reader
// read_map() owns the capacity keys of the same table).
struct MapFileConfig {
  std::string file;   // "" = no map named (the sim board may generate its scene)
  std::string hash;   // "blake2b-256:<64 hex>" as printed by `vf2map info`; "" = not pinned
};

[[nodiscard]] SafetyConfig read_safety(Section& s);
[[nodiscard]] BoardConfig read_board(Section& s);
[[nodiscard]] TelemetryConfig read_telemetry(Section& s);
[[nodiscard]] ViewerConfig read_viewer(Section& s);
// Reads only `file` and `hash` and does NOT call finish(): the caller passes the same Section to
// read_map() afterwards, which reads the rest and finishes it.
[[nodiscard]] MapFileConfig read_map_file_keys(Section& s);

[[nodiscard]] const char* board_name(BoardKind k);

}  // namespace vf2::config
