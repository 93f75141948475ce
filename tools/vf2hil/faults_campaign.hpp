#pragma once
// The fault-injection campaign of `vf2hil faults`: one seeded lockstep run = a world brought to Teleop,
// then T ticks of operator motion with 1–5 faults of random kinds at random ticks (overlaps allowed),
// every invariant checked every tick. Kept separate from the command so tests/hil_faults can replay a seed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "faults_common.hpp"

namespace vf2hil::faults {

enum class FaultKind : std::uint8_t {
  EStopPress,        // pressed for 1–400 ms, then released
  HeartbeatLoss,     // the safety node's heartbeat stops for 5–300 ms
  CanBusOff,         // our CAN controller reports bus-off (restart after 5–200 ms)
  CanErrorFrame,     // an error frame (protocol / controller / no-ack classes)
  StalePdo,          // TPDO1 dropped for 5–200 ms
  NodeDisconnect,    // the safety node's cable pulled for 5–200 ms
  DensoGarbage,      // 4–64 random bytes on the line
  DensoDropReplies,  // 1–5 replies dropped
  DensoDelayReplies, // 1–5 replies delayed by 1–40 ms
  DensoCorruptReplies,
  DensoTruncateReplies,
  DensoSilence,      // the robot controller sends nothing for 20–600 ms
  DensoDisconnect,   // cable pulled (nothing in, nothing out) for 20–600 ms
  DensoRobotError,   // a controller error code, cleared after 50–500 ms
  FalconGarbage,     // 1–48 random bytes to the host
  FalconShortPackets,// 1–20 runtime replies cut short
  FalconUnplug,      // unplugged, replugged after 5–500 ms (power cycle: firmware reload, homing)
  FalconNonFinite,   // a well-formed packet with saturated encoder counts (the "Inf" a device can send)
  FalconJump,        // the grip jumps across the workspace within one tick
  DeadmanRelease,    // the enable button released for 1–300 ms
  ClockStall,        // the tick runs 1.2–3 periods long (ManualClock advanced inside the tick)
  OverrunBurst,      // 11–30 overruns reported at once (beyond the per-second budget)
  MapSwap,           // a map rebuilt from the same cloud published in mid-motion
  kCount
};
inline constexpr std::size_t kFaultKinds = static_cast<std::size_t>(FaultKind::kCount);
[[nodiscard]] const char* to_string(FaultKind k);

struct CampaignOptions {
  std::uint64_t ticks = 3000;     // fault phase, after the world reached Teleop
  std::size_t map_points = 5000;  // of the bridge scene
  std::string out_dir = "faults-out";
  bool config_flash = false;      // flash + rollback of a configuration bundle while idle (FlashStore on DIR)
  std::vector<FaultKind> kinds;   // draw only these kinds (empty = all); for targeted tests
};

struct KindFigures {
  std::uint64_t injected = 0;
  std::uint64_t must_gate = 0;    // injections whose kind and size require gating within the bound
  std::uint64_t detected = 0;     // gated, or counted by the driver (anomaly counters moved)
  std::uint64_t gated = 0;
  std::uint64_t bound_ticks = 0;  // the bound used
  std::vector<double> reaction;   // ticks from injection to gated, for the must-gate injections
};

struct RunResult {
  std::uint64_t seed = 0;
  bool reached_teleop = false;
  std::uint64_t ticks = 0;
  std::array<KindFigures, kFaultKinds> kinds{};
  std::vector<std::string> violations;
  double min_clearance = 1e9;
  std::uint64_t telemetry_records = 0, telemetry_dropped = 0;
  std::uint64_t overruns = 0;
  std::string final_state;
  bool config_flash_ok = true;
  bool config_flash_done = false;
};

// One run; deterministic in `seed`.
[[nodiscard]] RunResult run_campaign(std::uint64_t seed, const CampaignOptions& opt);

}  // namespace vf2hil::faults
