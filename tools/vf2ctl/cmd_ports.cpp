// vf2ctl ports [--json]
// Lists the serial ports of this machine (libserialport) with USB VID:PID, serial number and
// description, marking likely DENSO cables, USB-serial adapters, FTDI devices and the Falcon, so a
// technician can pick robot_link.port. Exit 0 listed (also when there are none), 1 enumeration failed.
#include <cstdio>
#include <memory>
#include <string>

#include "command_registry.hpp"

#if __has_include("vf2/drivers/serial/port_list.hpp")
#include "vf2/drivers/serial/port_list.hpp"
#define VF2CTL_HAVE_SERIAL 1
#endif

namespace vf2ctl {
namespace {

#ifdef VF2CTL_HAVE_SERIAL
int run_ports(bool json) {
  namespace serial = vf2::drivers::serial;
  const serial::PortListResult r = serial::list_serial_ports();
  if (!r.ok) {
    std::fprintf(stderr, "vf2ctl ports: %s\n", r.error.c_str());
    return kExitFailed;
  }
  if (json) {
    std::printf("%s\n", serial::ports_to_json(r.ports).c_str());
    return kExitOk;
  }
  if (r.ports.empty()) {
    std::printf("no serial ports found (a pty or socat link is not listed: give its path directly)\n");
    return kExitOk;
  }
  std::printf("%-22s %-9s %-9s %-16s %-8s %s\n", "PORT", "TRANSPORT", "VID:PID", "SERIAL", "MARK", "DESCRIPTION");
  for (const auto& p : r.ports) {
    char ids[16] = "-";
    if (p.usb_vid >= 0) std::snprintf(ids, sizeof ids, "%04x:%04x", p.usb_vid & 0xFFFF, p.usb_pid & 0xFFFF);
    const char* mark = p.likely_denso ? "DENSO?" : p.likely_falcon ? "FALCON" : p.ftdi ? "FTDI" : p.usb_serial_adapter ? "USB-SER" : "";
    std::printf("%-22s %-9s %-9s %-16s %-8s %s\n", p.name.c_str(), p.transport.c_str(), ids,
                p.serial_number.empty() ? "-" : p.serial_number.c_str(), mark, p.description.c_str());
    if (!p.note.empty()) std::printf("%-22s   %s\n", "", p.note.c_str());
  }
  return kExitOk;
}
#else
int run_ports(bool) {
  std::fprintf(stderr, "vf2ctl ports: built without the serial driver (libserialport not found at build time)\n");
  return kExitFailed;
}
#endif

const Registrar ports_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* ports = app.add_subcommand("ports", "list serial ports (USB VID:PID, serial number, description), "
                                                "marking likely DENSO cables and FTDI devices");
  auto json = std::make_shared<bool>(false);
  ports->add_flag("--json", *json, "print a JSON array instead of a table");
  ports->callback([json, &exit_code] { exit_code = run_ports(*json); });
});

}  // namespace
}  // namespace vf2ctl
