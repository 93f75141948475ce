#include "vf2/hal/safety_io.hpp"

#include <cstdio>

namespace vf2::hal {

const char* describe_causes(std::uint32_t causes, char* buf, std::size_t size) {
  if (size == 0) return buf;
  buf[0] = '\0';
  struct Name { std::uint32_t bit; const char* text; };
  static constexpr Name kNames[] = {
      {kCauseNotActive, "not active"},
      {kCauseEstopPressed, "e-stop pressed or chain open"},
      {kCauseNoHeartbeat, "no node heartbeat"},
      {kCauseNodeNotOperational, "node not operational"},
      {kCauseNoInputs, "no inputs received yet"},
      {kCauseInputsStale, "inputs stale"},
      {kCauseBusOff, "CAN bus-off"},
      {kCauseErrorFrame, "CAN error frame"},
      {kCauseMalformedFrame, "malformed frame from the node"},
      {kCauseEmergency, "node emergency (EMCY)"},
      {kCauseChannelFault, "CAN channel fault"},
  };
  std::size_t used = 0;
  for (const Name& n : kNames) {
    if ((causes & n.bit) == 0 || used + 1 >= size) continue;
    const int w = std::snprintf(buf + used, size - used, "%s%s", used == 0 ? "" : ", ", n.text);
    if (w > 0) used += static_cast<std::size_t>(w);
    if (used >= size) used = size - 1;
  }
  if (used == 0) std::snprintf(buf, size, "none");
  return buf;
}

}  // namespace vf2::hal
