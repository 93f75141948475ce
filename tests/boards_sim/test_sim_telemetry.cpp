// SimWorld's telemetry carries the end effector: the blasting spot's position, stream direction and
// speed, and the desired stream direction — exactly the controller's values (the CSV's %.17g
// round-trips a double), NaN where the tick computed none.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim_rig.hpp"

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    FAIL("no column " << name);
    return 0;
  }
  [[nodiscard]] double num(std::size_t row, const std::string& name) const { return std::stod(rows[row][col(name)]); }
};

Csv read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  Csv c;
  std::string line;
  REQUIRE(std::getline(in, line));
  c.header = split(line);
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') c.rows.push_back(split(line));
  return c;
}

}  // namespace

TEST_CASE("Sim telemetry: the end effector's position, direction and speed as the controller computed them",
          "[sim][telemetry]") {
  using namespace sim_test;
  Rig rig("ee_telemetry");
  rig.to_teleop();
  // The hand moves 10 mm in 300 ms (a step would be refused by the device's jump guard and the cursor
  // held): the spot follows.
  for (int ms = 1; ms <= 300; ++ms) {
    rig.w->board->falcon_mock().set_grip_position(Vec3(0.0, 0.01 * ms / 300.0, 0.0));
    rig.run_ms(1);
  }
  const Vec3 last_p = rig.w->app->step_output().end_effector.p;
  const Vec3 last_n = rig.w->app->step_output().end_effector.R.col(2);
  const double last_speed = rig.w->app->step_output().end_effector_speed;
  ScenarioSummary s;
  rig.w->finish(s);
  REQUIRE(s.telemetry_dropped == 0);
  const Csv csv = read_csv(s.telemetry_csv);
  REQUIRE(csv.rows.size() == s.telemetry_records);

  const std::size_t last = csv.rows.size() - 1;
  CHECK(csv.num(last, "ee_position_x") == last_p.x());  // exact: %.17g round-trips
  CHECK(csv.num(last, "ee_position_y") == last_p.y());
  CHECK(csv.num(last, "ee_position_z") == last_p.z());
  CHECK(csv.num(last, "ee_direction_z") == last_n.z());
  CHECK(csv.num(last, "ee_speed") == last_speed);

  std::size_t ready = 0, teleop = 0, teleop_not_stepped = 0;
  double max_teleop_speed = 0.0;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const int state = std::stoi(csv.rows[r][csv.col("supervisor_state")]);
    const Vec3 n(csv.num(r, "ee_direction_x"), csv.num(r, "ee_direction_y"), csv.num(r, "ee_direction_z"));
    CHECK(std::abs(n.norm() - 1.0) < 1e-9);  // a unit direction on every tick
    if (state == static_cast<int>(SafetyState::Ready)) {
      ++ready;  // the controller does not step: no speed, no desired direction
      CHECK(csv.num(r, "teleop_mode") == 0.0);  // no teleop mode outside Teleop
      CHECK(std::isnan(csv.num(r, "ee_speed")));
      CHECK(std::isnan(csv.num(r, "target_direction_x")));
    } else if (state == static_cast<int>(SafetyState::Teleop)) {
      ++teleop;
      CHECK(csv.num(r, "teleop_mode") == 1.0);  // position (no button held)
      const double v = csv.num(r, "ee_speed");
      if (std::isnan(v)) {
        ++teleop_not_stepped;  // the haptic loop refused this tick's sample: the controller did not step
      } else {
        CHECK(v >= 0.0);
        max_teleop_speed = std::max(max_teleop_speed, v);
      }
      CHECK(std::isnan(csv.num(r, "target_direction_x")));  // Teleop drives a point only (TargetMode::Position)
    }
  }
  CHECK(ready > 0);
  CHECK(teleop > 250);
  CHECK(teleop_not_stepped * 100 < teleop);  // the exception, not the rule
  CHECK(max_teleop_speed > 0.0);
}

TEST_CASE("Sim telemetry: PathFollow records the path's stream direction as the desired direction", "[sim][telemetry]") {
  using namespace sim_test;
  Rig rig("ee_telemetry_path");
  rig.run_ms(700);
  const Vec3 p0 = rig.w->app->step_output().end_effector.p;
  const Vec3 dir = Vec3(1.0, 0.0, 0.2).normalized();
  const std::vector<Waypoint> path = {Waypoint{p0, dir, 0.25}, Waypoint{p0 + Vec3(0.0, 0.02, 0.0), dir, 0.25}};
  REQUIRE(rig.w->app->load_path(path.data(), path.size()) == Status::Ok);
  rig.w->app->request(runtime::Request::Reset);
  REQUIRE(rig.run_until(SafetyState::Ready, 500));
  rig.w->app->request(runtime::Request::Path);
  REQUIRE(rig.run_until(SafetyState::PathFollow, 50));
  rig.run_ms(200);
  ScenarioSummary s;
  rig.w->finish(s);
  const Csv csv = read_csv(s.telemetry_csv);
  std::size_t path_rows = 0;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (std::stoi(csv.rows[r][csv.col("supervisor_state")]) != static_cast<int>(SafetyState::PathFollow)) continue;
    ++path_rows;
    CHECK(csv.num(r, "target_direction_x") == Approx(dir.x()).epsilon(1e-12));
    CHECK(csv.num(r, "target_direction_z") == Approx(dir.z()).epsilon(1e-12));
    CHECK(std::isfinite(csv.num(r, "ee_speed")));
  }
  CHECK(path_rows > 150);
}

TEST_CASE("Sim telemetry: the teleop_mode column follows the grip's buttons (0 none, 1 position, 2 orientation, 3 stream)",
          "[sim][telemetry][teleop]") {
  using namespace sim_test;
  Rig rig("teleop_mode_telemetry");
  rig.to_teleop();
  std::uint8_t buttons = 0x1;
  rig.w->script = [&](Nanoseconds) { rig.w->board->falcon_mock().set_buttons(buttons); };
  rig.run_ms(200);
  buttons = 0x1 | 0x2;  // orientation
  rig.run_ms(200);
  buttons = 0x1 | 0x4;  // stream length
  rig.run_ms(200);
  buttons = 0x1;
  rig.run_ms(200);
  ScenarioSummary s;
  rig.w->finish(s);
  REQUIRE(s.telemetry_dropped == 0);
  const Csv csv = read_csv(s.telemetry_csv);
  std::array<int, 5> seen{};  // rows per code
  int last = -1, changes = 0;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const int code = static_cast<int>(csv.num(r, "teleop_mode"));
    REQUIRE(code >= 0);
    REQUIRE(code <= 4);
    ++seen[static_cast<std::size_t>(code)];
    if (code != last) ++changes;
    last = code;
  }
  CHECK(seen[0] > 0);    // before Teleop
  CHECK(seen[1] > 300);  // position: before and after the buttons
  CHECK(seen[2] > 190);  // orientation while button 2 was held
  CHECK(seen[3] > 190);  // stream length while button 3 was held
  CHECK(seen[4] == 0);   // no stylus on this board
  CHECK(changes == 5);   // none → position → orientation → stream → position
}
