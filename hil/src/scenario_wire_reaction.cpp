#include <cinttypes>
#include <cstdio>

#include "vf2/hil/wire_reaction.hpp"

#include "vf2/hil/board.hpp"

namespace vf2::hil {

const char* to_string(WireFigure::Status s) {
  switch (s) {
    case WireFigure::Status::Measured: return "measured";
    case WireFigure::Status::AlreadyOff: return "already off";
    case WireFigure::Status::NotSeen: return "not seen on the wire";
  }
  return "?";
}

namespace {

// `sig` level true = the output on. Off on its wire at or after `ref`.
WireFigure off_after(const mocks::WireSignal& sig, hal::Nanoseconds ref, hal::Nanoseconds* previous_last = nullptr) {
  WireFigure f;
  if (!sig.seen()) return f;
  bool known = false;
  const bool on = sig.level_at(ref, known);
  if (known && !on) {
    f.status = WireFigure::Status::AlreadyOff;
    return f;
  }
  const mocks::WireSignal::Edge e = sig.first_edge_to(false, ref);
  if (e.at == mocks::WireSignal::kNever) return f;
  f.status = WireFigure::Status::Measured;
  f.ns = e.at - ref;
  if (previous_last != nullptr) *previous_last = e.previous_last;
  return f;
}

}  // namespace

WireReaction measure_wire_reaction(SimBoard& board, hal::Nanoseconds reference) {
  WireReaction r;
  r.reference = reference;
  if (reference < 0) return r;
  mocks::MockSafetyNode& node = board.safety_node();
  r.blast_valve_off = off_after(node.wire_blast_valve(), reference);
  r.drive_enable_off = off_after(node.wire_outputs_on(), reference);
  hal::Nanoseconds last_j = mocks::WireSignal::kNever;
  r.robot_hold = off_after(board.denso_mock().wire_motion(), reference, &last_j);
  if (r.robot_hold.measured() && last_j != mocks::WireSignal::kNever) {
    r.robot_last_joint.status = WireFigure::Status::Measured;
    r.robot_last_joint.ns = last_j - reference;  // may be < 0: the last `$J` crossed before the reference
  }
  r.zero_force = off_after(board.falcon_mock().wire_force(), reference);
  return r;
}

hal::Nanoseconds estop_press_frame(SimBoard& board, hal::Nanoseconds from) {
  const mocks::WireSignal::Edge e = board.safety_node().wire_estop_open().first_edge_to(true, from);
  return e.at;
}

std::string format_wire_figure(const WireFigure& f, hal::Nanoseconds period) {
  if (!f.measured()) return to_string(f.status);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f ms (%" PRId64 " tick%s)", f.ms(), f.ticks(period), f.ticks(period) == 1 ? "" : "s");
  return buf;
}

}  // namespace vf2::hil
