#pragma once
// Reaction times measured on the wires, in the mocks' clock: from a reference event that crossed a
// wire (the e-stop press frame on the CAN bus, the last heartbeat before a dropout, the first Falcon
// packet with the dead-man released, ...) to the moment each gated output was off on ITS wire:
//   blast_valve_off   the first RPDO1 the safety node received with the blast valve off,
//   drive_enable_off  the first RPDO1 with drive enable AND blast valve off,
//   robot_hold        the `$H` that crossed the serial wire to the robot (its last `$J` beside it),
//   zero_force        the first host packet with all motor commands zero the Falcon received.
// Nothing here reads the controller's own state: a controller that gates late, or a driver that does
// not put the gate on the wire, shows up as a longer (or missing) figure.
#include <cstdint>
#include <string>

#include "vf2/hal/clock.hpp"

namespace vf2::boards {
class SimBoard;
}  // namespace vf2::boards

namespace vf2::hil {

using boards::SimBoard;

struct WireFigure {
  enum class Status : std::uint8_t {
    Measured,     // ns: reference → the output off on its wire
    AlreadyOff,   // the output was already off on its wire at the reference (nothing to react)
    NotSeen,      // the output never went off on its wire after the reference (or nothing crossed it)
  };
  Status status = Status::NotSeen;
  hal::Nanoseconds ns = 0;
  [[nodiscard]] bool measured() const { return status == Status::Measured; }
  [[nodiscard]] double ms() const { return static_cast<double>(ns) * 1e-6; }
  // Whole control periods (rounded up: an output off 0.4 ms after the reference took one tick).
  [[nodiscard]] std::int64_t ticks(hal::Nanoseconds period) const { return (ns + period - 1) / period; }
};
[[nodiscard]] const char* to_string(WireFigure::Status s);

struct WireReaction {
  hal::Nanoseconds reference = -1;  // mock clock; -1 = the reference event was not seen on its wire
  WireFigure blast_valve_off, drive_enable_off, robot_hold, zero_force;
  WireFigure robot_last_joint;      // reference → the last `$J` before that `$H` (Measured with robot_hold)
};

// The figures for a reference at `reference` (mock clock), as far as the wires show them now.
[[nodiscard]] WireReaction measure_wire_reaction(SimBoard& board, hal::Nanoseconds reference);
// The e-stop press frame: the first TPDO1 on the bus at or after `from` reporting the chain open; -1 none.
[[nodiscard]] hal::Nanoseconds estop_press_frame(SimBoard& board, hal::Nanoseconds from);

// One figure as text: "12.000 ms (12 ticks)", "already off", "not seen on the wire".
[[nodiscard]] std::string format_wire_figure(const WireFigure& f, hal::Nanoseconds period);

}  // namespace vf2::hil
