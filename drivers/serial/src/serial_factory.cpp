// Backend choice for a configured serial port — see serial_factory.hpp.
#include "vf2/drivers/serial/serial_factory.hpp"

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <climits>
#include <cstdlib>

#include "vf2/drivers/serial/libserialport_stream.hpp"
#include "vf2/drivers/serial/termios_stream.hpp"

namespace vf2::drivers::serial {

bool is_pseudo_terminal(const std::string& path) {
  char resolved[PATH_MAX];
  if (::realpath(path.c_str(), resolved) == nullptr) return false;
  const std::string real(resolved);
  if (real.rfind("/dev/pts/", 0) == 0) return true;
  struct stat st {};
  if (::stat(resolved, &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned int maj = major(st.st_rdev);
  return maj >= 136 && maj <= 143;  // Unix98 pty slaves (Documentation/admin-guide/devices.txt)
}

std::unique_ptr<hal::ByteStream> make_serial_stream(const std::string& port, std::uint32_t baud,
                                                    config::SerialBackend backend) {
  const bool use_termios = backend == config::SerialBackend::Termios ||
                           (backend == config::SerialBackend::Auto && is_pseudo_terminal(port));
  if (use_termios) return std::make_unique<TermiosStream>(port, baud);
  return std::make_unique<LibSerialPortStream>(port, baud);
}

}  // namespace vf2::drivers::serial
