#include "vf2/boards/sim_board.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <unistd.h>

namespace vf2::boards {

SimBoardParams default_sim_params(const std::string& firmware_dir, std::uint64_t seed) {
  SimBoardParams p;
  // A 1 KiB stand-in image from a seeded xorshift: clearly not Novint's firmware, same bytes every run.
  std::vector<std::uint8_t> image(1024);
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + 1;
  for (auto& b : image) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  std::filesystem::create_directories(firmware_dir);
  // One file per seed, written to a private name and renamed into place, so concurrent runs (ctest -j)
  // never read each other's half-written image.
  const std::string path =
      (std::filesystem::path(firmware_dir) / ("falcon_sim_test_image-" + std::to_string(seed) + ".bin")).string();
  const std::string tmp = path + "." + std::to_string(::getpid()) + "-" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())) + ".tmp";
  std::ofstream(tmp, std::ios::binary).write(reinterpret_cast<const char*>(image.data()),
                                             static_cast<std::streamsize>(image.size()));
  std::filesystem::rename(tmp, path);
  p.falcon.firmware_path = path;
  p.mock_falcon.firmware = image;
  p.mock_falcon.firmware_running = false;
  p.robot_link.baud = 115'200;
  p.robot_link.mode = config::RobotLinkMode::ClosedLoop;
  p.mock_denso.baud = 115'200;
  p.mock_denso.response_time = 2'700'000;  // thesis §4.5.2
  p.mock_node.node_id = p.safety.node_id;
  p.mock_node.controller_node_id = p.safety.controller_node_id;
  return p;
}

std::string sim_firmware_dir() { return (std::filesystem::temp_directory_path() / "vf2-sim-firmware").string(); }

SimBoard::SimBoard(const SimBoardParams& params)
    : params_(params),
      falcon_link_(wire_),
      mock_falcon_(wire_, params.mock_falcon),
      falcon_(falcon_link_, params.falcon),
      mock_denso_(pipe_.device(), params.mock_denso),
      denso_(pipe_.host(), params.robot_link),
      node_(bus_.endpoint(1), params.mock_node),
      safety_(bus_.endpoint(0), params.safety),
      mock_stylus_(stylus_pipe_.device(), params.mock_stylus),
      stylus_(stylus_pipe_.host()) {
  // The devices' ends of the cables are "plugged in" from the start; the drivers open their own ends.
  (void)pipe_.device().open();
  if (params.six_dof_stylus) (void)stylus_pipe_.device().open();
}

void SimBoard::power_on(hal::Nanoseconds now) {
  (void)bus_.endpoint(1).open();
  node_.power_on(now);
}

void SimBoard::step_devices(hal::Nanoseconds now) {
  mock_falcon_.step(now);
  mock_denso_.step(now);
  node_.step(now);
  if (params_.six_dof_stylus) mock_stylus_.step(now);
}

}  // namespace vf2::boards
