// Serial-port enumeration through libserialport, and the marks that help a technician pick the
// robot's port — see port_list.hpp.
#include "vf2/drivers/serial/port_list.hpp"

#include <libserialport.h>

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace vf2::drivers::serial {

namespace {
std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}
std::string or_empty(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

struct KnownBridge {
  int vid;
  const char* chip;
};
// USB–RS-232 bridge chips commonly found in adapters and in robot teach/serial cables.
constexpr KnownBridge kBridges[] = {
    {0x0403, "FTDI"}, {0x067B, "Prolific PL2303"}, {0x10C4, "Silicon Labs CP210x"}, {0x1A86, "WCH CH34x"}};

void json_string(std::string& out, const std::string& s) {
  out += '"';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}
}  // namespace

void classify_port(SerialPortInfo& p) {
  p.ftdi = p.usb_vid == 0x0403;
  p.usb_serial_adapter = false;
  p.likely_denso = false;
  p.likely_falcon = false;
  p.note.clear();
  const std::string text = upper(p.description + " " + p.manufacturer + " " + p.product);
  if (p.usb_vid == 0x0403 && (p.usb_pid == 0xCB48 || text.find("FALCON") != std::string::npos)) {
    p.likely_falcon = true;
    p.note = "Novint Falcon (FTDI 0403:CB48): the haptic device, not a robot port";
    return;
  }
  for (const auto& b : kBridges) {
    if (p.usb_vid == b.vid) {
      p.usb_serial_adapter = true;
      p.note = std::string(b.chip) + " USB-serial adapter: a candidate for the robot's RS-232C cable";
    }
  }
  if (text.find("DENSO") != std::string::npos) {
    p.likely_denso = true;
    p.note = "names DENSO: likely the robot controller's cable";
  } else if (p.transport == "native" && p.note.empty()) {
    p.note = "on-board UART: usable for the robot if wired to its RS-232C port";
  }
}

PortListResult list_serial_ports() {
  PortListResult result;
  sp_port** list = nullptr;
  if (sp_list_ports(&list) != SP_OK) {
    char* msg = sp_last_error_message();
    result.error = std::string("cannot enumerate serial ports: ") + (msg != nullptr ? msg : "unknown error");
    if (msg != nullptr) sp_free_error_message(msg);
    return result;
  }
  for (sp_port** it = list; *it != nullptr; ++it) {
    sp_port* port = *it;
    SerialPortInfo p;
    p.name = or_empty(sp_get_port_name(port));
    p.description = or_empty(sp_get_port_description(port));
    switch (sp_get_port_transport(port)) {
      case SP_TRANSPORT_NATIVE: p.transport = "native"; break;
      case SP_TRANSPORT_USB: p.transport = "usb"; break;
      case SP_TRANSPORT_BLUETOOTH: p.transport = "bluetooth"; break;
    }
    if (p.transport == "usb") {
      int vid = -1;
      int pid = -1;
      if (sp_get_port_usb_vid_pid(port, &vid, &pid) == SP_OK) {
        p.usb_vid = vid;
        p.usb_pid = pid;
      }
      p.manufacturer = or_empty(sp_get_port_usb_manufacturer(port));
      p.product = or_empty(sp_get_port_usb_product(port));
      p.serial_number = or_empty(sp_get_port_usb_serial(port));
    }
    classify_port(p);
    result.ports.push_back(std::move(p));
  }
  sp_free_port_list(list);
  std::sort(result.ports.begin(), result.ports.end(),
            [](const SerialPortInfo& a, const SerialPortInfo& b) { return a.name < b.name; });
  result.ok = true;
  return result;
}

std::string ports_to_json(const std::vector<SerialPortInfo>& ports) {
  std::string out = "[";
  for (std::size_t i = 0; i < ports.size(); ++i) {
    const SerialPortInfo& p = ports[i];
    char ids[64];
    out += i ? ",\n  {" : "\n  {";
    out += "\"name\": ";
    json_string(out, p.name);
    out += ", \"description\": ";
    json_string(out, p.description);
    out += ", \"transport\": ";
    json_string(out, p.transport);
    if (p.usb_vid >= 0) {
      std::snprintf(ids, sizeof ids, ", \"usb_vid\": \"%04x\", \"usb_pid\": \"%04x\"", p.usb_vid & 0xFFFF,
                    p.usb_pid & 0xFFFF);
      out += ids;
    } else {
      out += ", \"usb_vid\": null, \"usb_pid\": null";
    }
    out += ", \"manufacturer\": ";
    json_string(out, p.manufacturer);
    out += ", \"product\": ";
    json_string(out, p.product);
    out += ", \"serial_number\": ";
    json_string(out, p.serial_number);
    out += std::string(", \"ftdi\": ") + (p.ftdi ? "true" : "false");
    out += std::string(", \"usb_serial_adapter\": ") + (p.usb_serial_adapter ? "true" : "false");
    out += std::string(", \"likely_denso\": ") + (p.likely_denso ? "true" : "false");
    out += std::string(", \"likely_falcon\": ") + (p.likely_falcon ? "true" : "false");
    out += ", \"note\": ";
    json_string(out, p.note);
    out += "}";
  }
  out += ports.empty() ? "]" : "\n]";
  return out;
}

}  // namespace vf2::drivers::serial
