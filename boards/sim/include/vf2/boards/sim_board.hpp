#pragma once
// The sim board (after ArduPilot's SITL): the REAL drivers — FalconDevice, DensoLink, SafetyIoNode —
// talking to the mocks through in-memory transports, so a run exercises every driver down to its
// bytes and frames. Only the last mile differs: the USB chip (FtdiWire), the UART (MemoryBytePipe,
// whose baud rate the MockDenso models) and the kernel CAN socket (MemoryCanBus).
#include <memory>
#include <string>

#include "vf2/config/falcon_config.hpp"
#include "vf2/config/robot_link_config.hpp"
#include "vf2/config/safety_io_config.hpp"
#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/drivers/falcon/falcon_device.hpp"
#include "vf2/drivers/stylus/stylus_device.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/ftdi_link.hpp"
#include "vf2/mocks/memory_can_bus.hpp"
#include "vf2/mocks/mock_denso.hpp"
#include "vf2/mocks/mock_falcon.hpp"
#include "vf2/mocks/mock_safety_node.hpp"
#include "vf2/mocks/mock_stylus.hpp"

namespace vf2::boards {

struct SimBoardParams {
  config::FalconConfig falcon{};
  config::RobotLinkConfig robot_link{};
  config::SafetyIoConfig safety{};
  mocks::MockFalconConfig mock_falcon{};
  mocks::MockDensoConfig mock_denso{};
  mocks::MockSafetyNodeConfig mock_node{};
  // true: the haptic device is the 6-DOF stylus (StylusDevice ↔ MockStylus over a MemoryBytePipe)
  // instead of the Falcon; the runtime's haptic.device must then be a 6-DOF kind.
  bool six_dof_stylus = false;
  mocks::MockStylusConfig mock_stylus{};
};

// Defaults for the simulation: the mock Falcon powers up in its bootloader and the driver uploads a
// synthetic test image (the real Novint image is not ours to ship: the sim writes a seeded stand-in to
// `firmware_dir` and both the driver and the mock use it, so power-up and every replug exercise the real
// loader); the DENSO link at 115,200 baud in closed loop with the thesis's 2.7 ms response time; the
// safety node at the CANopen defaults.
[[nodiscard]] SimBoardParams default_sim_params(const std::string& firmware_dir, std::uint64_t seed = 1);
// Where the sim keeps that stand-in image: a folder under the system's temporary directory
// ($TMPDIR or /tmp), never the user's run folder — it is an implementation detail of the simulation.
[[nodiscard]] std::string sim_firmware_dir();

class SimBoard {
 public:
  explicit SimBoard(const SimBoardParams& params);
  SimBoard(const SimBoard&) = delete;
  SimBoard& operator=(const SimBoard&) = delete;

  [[nodiscard]] hal::HapticDevice& haptic() {
    if (params_.six_dof_stylus) return stylus_;
    return falcon_;
  }
  [[nodiscard]] hal::RobotLink& robot() { return denso_; }
  [[nodiscard]] hal::SafetyIo& safety() { return safety_; }

  [[nodiscard]] mocks::MockFalcon& falcon_mock() { return mock_falcon_; }
  [[nodiscard]] mocks::MockDenso& denso_mock() { return mock_denso_; }
  [[nodiscard]] mocks::MockStylus& stylus_mock() { return mock_stylus_; }
  [[nodiscard]] mocks::MockSafetyNode& safety_node() { return node_; }
  [[nodiscard]] hal::FtdiWire& falcon_wire() { return wire_; }
  [[nodiscard]] hal::MemoryBytePipe& robot_cable() { return pipe_; }
  [[nodiscard]] const SimBoardParams& params() const { return params_; }

  // Powers the mocks on at `now` (the safety node boots, the robot controller listens).
  void power_on(hal::Nanoseconds now);
  // Advances every mock to `now`: they consume what the drivers wrote and produce their replies.
  void step_devices(hal::Nanoseconds now);

 private:
  SimBoardParams params_;
  hal::FtdiWire wire_;
  hal::FtdiMemoryLink falcon_link_;
  mocks::MockFalcon mock_falcon_;
  drivers::falcon::FalconDevice falcon_;
  hal::MemoryBytePipe pipe_;
  mocks::MockDenso mock_denso_;
  drivers::denso::DensoLink denso_;
  mocks::MemoryCanBus bus_;
  mocks::MockSafetyNode node_;
  drivers::estop_can::SafetyIoNode safety_;
  hal::MemoryBytePipe stylus_pipe_;
  mocks::MockStylus mock_stylus_;
  drivers::stylus::StylusDevice stylus_;
};

}  // namespace vf2::boards
