// drivers/serial: the termios backend on a pty (bytes both ways, CR untouched, timeouts, hang-up),
// its refusals, libserialport's refusals, backend selection, and the port classification marks.
#include <catch2/catch.hpp>

#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "vf2/drivers/serial/libserialport_stream.hpp"
#include "vf2/drivers/serial/port_list.hpp"
#include "vf2/drivers/serial/serial_factory.hpp"
#include "vf2/drivers/serial/termios_stream.hpp"

namespace serial = vf2::drivers::serial;
using vf2::hal::StreamError;

namespace {
struct Pty {
  Pty() {
    termios raw{};
    ::cfmakeraw(&raw);
    char name[128] = {};
    REQUIRE(::openpty(&master, &slave, name, &raw, nullptr) == 0);
    slave_name = name;
  }
  ~Pty() {
    if (slave >= 0) ::close(slave);
  }
  int master = -1, slave = -1;
  std::string slave_name;
};
serial::SerialPortInfo port(std::string name, std::string desc, std::string transport = "usb", int vid = -1,
                            int pid = -1, std::string manufacturer = "", std::string product = "",
                            std::string serial_number = "") {
  serial::SerialPortInfo p;
  p.name = std::move(name);
  p.description = std::move(desc);
  p.transport = std::move(transport);
  p.usb_vid = vid;
  p.usb_pid = pid;
  p.manufacturer = std::move(manufacturer);
  p.product = std::move(product);
  p.serial_number = std::move(serial_number);
  return p;
}
std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
}  // namespace

TEST_CASE("termios backend carries frames both ways over a pty, CR intact, with a read timeout") {
  Pty pty;
  serial::TermiosStream host(pty.slave_name, 38'400);
  REQUIRE(host.open() == StreamError::Ok);
  auto robot = serial::TermiosStream::adopt(pty.master, "master");
  REQUIRE(robot->open() == StreamError::Ok);
  const std::string frame = "$Q,00001*4C\r";
  REQUIRE(host.write(bytes(frame), 10'000'000).bytes == frame.size());
  std::array<std::uint8_t, 64> buf{};
  std::string got;
  for (int i = 0; i < 50 && got.size() < frame.size(); ++i) {
    const auto r = robot->read(buf, 10'000'000);
    REQUIRE(r.ok());
    got.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
  }
  CHECK(got == frame);  // raw mode: no CR→NL, no echo
  REQUIRE(robot->write(bytes("$A,00001*5C\r"), 10'000'000).bytes == 12);
  got.clear();
  for (int i = 0; i < 50 && got.size() < 12; ++i) {
    const auto r = host.read(buf, 10'000'000);
    REQUIRE(r.ok());
    got.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
  }
  CHECK(got == "$A,00001*5C\r");
  // Nothing to read: returns after the timeout with zero bytes, not an error.
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = host.read(buf, 20'000'000);
  const auto waited = std::chrono::steady_clock::now() - t0;
  CHECK(r.ok());
  CHECK(r.bytes == 0);
  CHECK(waited >= std::chrono::milliseconds(19));
  CHECK(host.read(buf, 0).bytes == 0);  // timeout 0 never waits
}

TEST_CASE("termios backend reports a hang-up as Disconnected") {
  Pty pty;
  serial::TermiosStream host(pty.slave_name, 115'200);
  REQUIRE(host.open() == StreamError::Ok);
  ::close(pty.master);  // the far end goes away
  std::array<std::uint8_t, 16> buf{};
  const auto r = host.read(buf, 10'000'000);
  CHECK(r.error == StreamError::Disconnected);
  CHECK_FALSE(host.detail().empty());
}

TEST_CASE("termios backend refuses what it cannot do, with a reason") {
  serial::TermiosStream missing("/dev/does-not-exist-vf2", 38'400);
  CHECK(missing.open() == StreamError::OpenFailed);
  CHECK(std::string(missing.detail()).find("/dev/does-not-exist-vf2") != std::string::npos);
  serial::TermiosStream odd("/dev/null", 12'345);
  CHECK(odd.open() == StreamError::InvalidArgument);
  CHECK(std::string(odd.detail()).find("12345") != std::string::npos);
  serial::TermiosStream not_tty("/dev/null", 38'400);
  CHECK(not_tty.open() == StreamError::OpenFailed);  // not a terminal
  std::array<std::uint8_t, 4> buf{};
  CHECK(not_tty.read(buf, 0).error == StreamError::NotOpen);
  CHECK(serial::supported_baud(115'200));
  CHECK_FALSE(serial::supported_baud(230'400));
}

TEST_CASE("libserialport backend: clear error for a missing port and for a pty it cannot drive") {
  serial::LibSerialPortStream missing("/dev/ttyDOESNOTEXIST", 38'400);
  CHECK(missing.open() == StreamError::OpenFailed);
  CHECK_FALSE(missing.detail().empty());
  std::array<std::uint8_t, 4> buf{};
  CHECK(missing.read(buf, 0).error == StreamError::NotOpen);
  // libserialport 0.1.1 cannot open a pseudo-terminal (it asks for modem lines): that is why the
  // termios backend exists. If a newer libserialport can, the pty simply works — both are fine here;
  // what must never happen is an Ok that then fails every read.
  Pty pty;
  serial::LibSerialPortStream lsp(pty.slave_name, 38'400);
  const StreamError e = lsp.open();
  if (e == StreamError::Ok) {
    CHECK(lsp.read(buf, 0).ok());
  } else {
    CHECK(e == StreamError::OpenFailed);
    CHECK_FALSE(lsp.detail().empty());
  }
  INFO("libserialport on a pty: " << vf2::hal::to_string(e) << " " << lsp.detail());
}

TEST_CASE("backend selection: termios for ptys and their symlinks, libserialport for real ports") {
  Pty pty;
  CHECK(serial::is_pseudo_terminal(pty.slave_name));
  const std::string link = "/tmp/vf2-denso-test-link-" + std::to_string(::getpid());
  ::unlink(link.c_str());
  REQUIRE(::symlink(pty.slave_name.c_str(), link.c_str()) == 0);  // what socat's link= makes
  CHECK(serial::is_pseudo_terminal(link));
  auto s = serial::make_serial_stream(link, 38'400, vf2::config::SerialBackend::Auto);
  CHECK(dynamic_cast<serial::TermiosStream*>(s.get()) != nullptr);
  CHECK(s->open() == StreamError::Ok);
  ::unlink(link.c_str());
  CHECK_FALSE(serial::is_pseudo_terminal("/dev/null"));
  CHECK_FALSE(serial::is_pseudo_terminal("/dev/nonexistent"));
  auto real = serial::make_serial_stream("/dev/ttyUSB7", 38'400, vf2::config::SerialBackend::Auto);
  CHECK(dynamic_cast<serial::LibSerialPortStream*>(real.get()) != nullptr);
  auto forced = serial::make_serial_stream("/dev/ttyUSB7", 38'400, vf2::config::SerialBackend::Termios);
  CHECK(dynamic_cast<serial::TermiosStream*>(forced.get()) != nullptr);
}

TEST_CASE("port classification marks DENSO cables, FTDI, known adapters and the Falcon") {
  serial::SerialPortInfo ftdi = port("/dev/ttyUSB0", "FT232R USB UART", "usb", 0x0403, 0x6001, "FTDI", "FT232R USB UART",
                              "A10K3XYZ");
  serial::classify_port(ftdi);
  CHECK(ftdi.ftdi);
  CHECK(ftdi.usb_serial_adapter);
  CHECK_FALSE(ftdi.likely_denso);
  CHECK_FALSE(ftdi.likely_falcon);

  serial::SerialPortInfo denso = port("/dev/ttyUSB1", "USB-Serial", "usb", 0x067B, 0x2303, "DENSO WAVE", "RS-232C cable", "");
  serial::classify_port(denso);
  CHECK(denso.likely_denso);
  CHECK(denso.usb_serial_adapter);
  CHECK_FALSE(denso.ftdi);
  CHECK(denso.note.find("DENSO") != std::string::npos);

  serial::SerialPortInfo lower = port("/dev/ttyUSB2", "denso robot cable", "usb", 0x10C4, 0xEA60, "", "", "");
  serial::classify_port(lower);
  CHECK(lower.likely_denso);  // case does not matter

  serial::SerialPortInfo falcon = port("/dev/ttyUSB3", "FALCON HAPTIC", "usb", 0x0403, 0xCB48, "NOVINT", "FALCON HAPTIC", "F1");
  serial::classify_port(falcon);
  CHECK(falcon.likely_falcon);
  CHECK(falcon.ftdi);
  CHECK_FALSE(falcon.likely_denso);

  serial::SerialPortInfo uart = port("/dev/ttyS0", "ttyS0", "native");
  serial::classify_port(uart);
  CHECK_FALSE(uart.usb_serial_adapter);
  CHECK(uart.note.find("on-board") != std::string::npos);

  const std::string json = serial::ports_to_json({ftdi, falcon});
  CHECK(json.find("\"usb_vid\": \"0403\", \"usb_pid\": \"6001\"") != std::string::npos);
  CHECK(json.find("\"serial_number\": \"A10K3XYZ\"") != std::string::npos);
  CHECK(json.find("\"likely_falcon\": true") != std::string::npos);
  CHECK(serial::ports_to_json({}) == "[]");
  serial::SerialPortInfo quote = port("/dev/x", "a \"q\" \\ b");
  CHECK(serial::ports_to_json({quote}).find("a \\\"q\\\" \\\\ b") != std::string::npos);
}

TEST_CASE("the port lister runs on this machine") {
  const auto r = serial::list_serial_ports();
  INFO(r.error);
  CHECK(r.ok);
  for (const auto& p : r.ports) CHECK_FALSE(p.name.empty());
}
