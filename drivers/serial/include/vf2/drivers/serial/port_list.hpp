#pragma once
// Serial ports present on this machine (libserialport), with what we can tell about each one.
#include <string>
#include <vector>

namespace vf2::drivers::serial {

struct SerialPortInfo {
  std::string name;           // /dev/ttyUSB0, /dev/ttyS0, ...
  std::string description;    // libserialport's one-line description
  std::string transport;      // "native", "usb", "bluetooth"
  int usb_vid = -1;           // -1 when not USB
  int usb_pid = -1;
  std::string manufacturer;
  std::string product;
  std::string serial_number;
  // Marks (classify_port):
  bool ftdi = false;          // FTDI chip (VID 0x0403)
  bool usb_serial_adapter = false;  // a known USB–RS-232 bridge chip (FTDI, Prolific, Silicon Labs, WCH)
  bool likely_denso = false;  // names DENSO in its strings: a DENSO cable or adapter
  bool likely_falcon = false; // the Novint Falcon's FTDI (0403:CB48, "FALCON HAPTIC"): not a robot port
  std::string note;           // why it was marked, for the technician
};

// Applies the marks above from the port's ids and strings. Pure; unit-tested.
void classify_port(SerialPortInfo& p);

struct PortListResult {
  bool ok = false;
  std::string error;  // when !ok
  std::vector<SerialPortInfo> ports;
};
[[nodiscard]] PortListResult list_serial_ports();

// JSON array of the ports (stable key order), for `vf2ctl ports --json`.
[[nodiscard]] std::string ports_to_json(const std::vector<SerialPortInfo>& ports);

}  // namespace vf2::drivers::serial
