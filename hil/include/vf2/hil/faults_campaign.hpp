#pragma once
// The fault-injection campaign of `vf2hil faults`: one seeded lockstep run = a world brought to Teleop,
// then T ticks of operator motion with 1–5 faults of random kinds at random ticks (overlaps allowed),
// every invariant checked every tick. Kept separate from the command so tests/hil_faults can replay a seed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vf2/hil/faults_common.hpp"
#include "vf2/hil/board.hpp"

namespace vf2::hil::faults {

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
  FalconSilent,      // plugged (still enumerated) but sends nothing for 1–300 ms (issue 16); drawn apart, below
  kCount
};
inline constexpr std::size_t kFaultKinds = static_cast<std::size_t>(FaultKind::kCount);
// The kinds of the schedule's main draw. Kinds added later (FalconSilent) come from a second random stream of
// the seed, so the faults, ticks and sizes every earlier seed drew stay the same (its regressions replay).
inline constexpr std::size_t kMainDrawKinds = static_cast<std::size_t>(FaultKind::FalconSilent);
[[nodiscard]] const char* to_string(FaultKind k);

// The bounds, fixed per fault kind from the sim board's configuration, in ONE table (RELIABILITY.md,
// "Bounds"). Nothing in a run stretches them: a robot error that another robot-link fault in the
// schedule may hide gets the table's "overlapped" row, chosen from the schedule when it is injected.
struct BoundTable {
  std::array<Gate, kFaultKinds> gate{};             // None: need not gate (still every invariant holds)
  std::array<std::uint64_t, kFaultKinds> bound{};   // ticks from injection to the gate in the supervisor
  std::array<std::uint64_t, kFaultKinds> min_ticks{};  // shorter injections need not gate (not detectable)
  std::uint64_t robot_error_overlapped = 0;         // a robot error while a line fault may hide the $E
  std::uint64_t stop_ticks = 0;                     // Stopping → EStopLatched/Fault at the latest
  std::uint64_t can_latency = 0;                    // gate → the RPDO at the node (ticks)
  std::uint64_t usb_latency = 0;                    // gate → the zero-force packet at the Falcon
  std::uint64_t line_latency = 0;                   // gate → the last $J has crossed the serial wire
};
[[nodiscard]] BoundTable bound_table(const vf2::boards::SimBoardParams& board, const vf2::runtime::AppParams& app);

// The outputs whose reaction is measured on their wires (vf2/hil/wire_reaction.hpp).
inline constexpr std::size_t kWireOutputs = 4;  // blast valve off, drive enable off, robot hold, zero force
[[nodiscard]] const char* wire_output_name(std::size_t i);

struct CampaignOptions {
  std::uint64_t ticks = 3000;     // fault phase, after the world reached Teleop
  std::size_t map_points = 5000;  // of the bridge scene
  std::string out_dir = "faults-out";
  bool config_flash = false;      // flash + rollback of a configuration bundle while idle (FlashStore on DIR)
  std::vector<FaultKind> kinds;   // draw only these kinds (empty = all); for targeted tests
  // Issue 20: a plywood panel under the deck where the operator's stream goes (campaign_restricted_panel),
  // handed to the control task as its restricted map, so invariant 5 — never the valve open on its wire with
  // the arm's stream within the restricted clearance — is exercised, not only present. `interlock` false is
  // its negative control (the blast-valve interlock off: invariant 5 must fire).
  bool restricted_panel = false;
  bool interlock = true;
};

// The campaign's restricted panel: 12 mm plywood fixed under the deck (z = BridgeLayout::ceiling_z) over
// x ∈ [0.80, 1.20], y ∈ [−0.30, 0.30] m, as points on a 20 mm grid on its lower face.
[[nodiscard]] std::vector<MapPoint> campaign_restricted_panel();

struct KindFigures {
  std::uint64_t injected = 0;
  std::uint64_t must_gate = 0;    // injections whose kind and size require gating within the bound
  std::uint64_t detected = 0;     // gated, or counted by the driver (anomaly counters moved)
  std::uint64_t gated = 0;
  std::uint64_t bound_ticks = 0;  // the bound used
  std::vector<double> reaction;   // ticks from injection to gated (supervisor), for the must-gate injections
  // Wire to wire, in the mocks' clock (ms), from the fault's reference on its wire (RELIABILITY.md)
  // to each output off on its own wire; and how often the output was already off / never seen off.
  std::array<std::vector<double>, kWireOutputs> wire_ms{};
  std::array<std::uint64_t, kWireOutputs> wire_already_off{}, wire_not_seen{};
};

struct RunResult {
  std::uint64_t seed = 0;
  bool reached_teleop = false;
  std::uint64_t ticks = 0;
  std::array<KindFigures, kFaultKinds> kinds{};
  std::vector<std::string> violations;
  // Must-gate faults not counted as gated, and faults gated only on leaving a power-up state, each with why.
  std::vector<std::string> excused;
  double min_clearance = 1e9;
  double min_self_clearance = 1e9, min_platform_clearance = 1e9;  // 1e9: nothing measured
  std::uint64_t self_intrusion_ticks = 0, platform_intrusion_ticks = 0;
  std::uint64_t telemetry_records = 0, telemetry_dropped = 0;
  std::uint64_t overruns = 0;
  std::string final_state;
  bool config_flash_ok = true;
  bool config_flash_done = false;
  // m, the closest the arm's stream came to a restricted point while the valve was open on its wire
  // (1e9: never open with a restricted map loaded)
  double min_restricted_valve_open = 1e9;
};

// One run; deterministic in `seed`.
[[nodiscard]] RunResult run_campaign(std::uint64_t seed, const CampaignOptions& opt);

}  // namespace vf2::hil::faults
