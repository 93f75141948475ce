#pragma once
// Picks the backend for a configured port: termios for pseudo-terminals (which libserialport 0.1.1
// cannot open), libserialport for everything else, unless the configuration forces one.
#include <memory>
#include <string>

#include "vf2/config/robot_link_config.hpp"
#include "vf2/hal/byte_stream.hpp"

namespace vf2::drivers::serial {

// true when `path` (after following symlinks, as socat's link= makes) is a Unix98 pseudo-terminal.
[[nodiscard]] bool is_pseudo_terminal(const std::string& path);

// The stream is returned closed; open() it (DensoLink::activate does).
[[nodiscard]] std::unique_ptr<hal::ByteStream> make_serial_stream(const std::string& port, std::uint32_t baud,
                                                                  config::SerialBackend backend);

}  // namespace vf2::drivers::serial
