// PathFollow (§3.7.2.2): constant-speed target along a pre-planned raster.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "vf2/core/path.hpp"

using namespace vf2;

TEST_CASE("A 600 x 300 mm raster with 50 mm rows is a boustrophedon", "[path]") {
  std::array<Waypoint, 64> pts{};
  const std::size_t n = make_raster(Vec3(1.0, -0.3, 1.2), Vec3::UnitY(), -Vec3::UnitZ(), 0.6, 0.3, 0.05,
                                    Vec3::UnitX(), 0.25, pts.data(), pts.size());
  REQUIRE(n == 14);  // 7 rows × 2 ends
  REQUIRE((pts[0].position - Vec3(1.0, -0.3, 1.2)).norm() < 1e-12);
  REQUIRE((pts[1].position - Vec3(1.0, 0.3, 1.2)).norm() < 1e-12);
  REQUIRE((pts[2].position - Vec3(1.0, 0.3, 1.15)).norm() < 1e-12);  // next row starts at the far end
  REQUIRE((pts[13].position - Vec3(1.0, 0.3, 0.9)).norm() < 1e-12);  // row 6 runs forward again
  REQUIRE(make_raster(Vec3::Zero(), Vec3::UnitY(), Vec3::UnitZ(), 0.6, 0.3, 0.0, Vec3::UnitX(), 0.25, pts.data(),
                      pts.size()) == 0);
  REQUIRE(make_raster(Vec3::Zero(), Vec3::UnitY(), Vec3::UnitZ(), 0.6, 0.3, 0.05, Vec3::UnitX(), 0.25, pts.data(),
                      5) == 4);  // capacity respected
}

TEST_CASE("The target moves at exactly the configured speed along the path", "[path]") {
  std::array<Waypoint, 64> pts{};
  const std::size_t n = make_raster(Vec3::Zero(), Vec3::UnitY(), -Vec3::UnitZ(), 0.6, 0.3, 0.05, Vec3::UnitX(), 0.25,
                                    pts.data(), pts.size());
  PathFollower f;
  REQUIRE(f.load(pts.data(), n) == Status::Ok);
  REQUIRE(f.length() == Approx(7 * 0.6 + 6 * 0.05));
  for (double v : {0.015, 0.035, 0.075}) {
    REQUIRE(f.set_speed(v) == Status::Ok);
    f.restart();
    Vec3 prev = f.current().target.position;
    double travelled = 0.0;
    int ticks = 0;
    while (!f.current().finished && ticks < 1000000) {
      const PathTarget t = f.advance(1e-3);
      travelled += (t.target.position - prev).norm();
      prev = t.target.position;
      ++ticks;
      if (!t.finished && ticks % 997 == 0) REQUIRE(t.arc_length == Approx(v * 1e-3 * ticks).epsilon(1e-9));
    }
    REQUIRE(f.current().finished);
    // Corners are cut by at most one tick's chord: the straight-line sum equals the length within that.
    REQUIRE(travelled == Approx(f.length()).margin(13 * v * 1e-3));
    REQUIRE(ticks == Approx(f.length() / (v * 1e-3)).margin(2.0));  // the last tick may land on the end exactly
  }
}

TEST_CASE("Pausing (dt = 0) holds the target, direction and stream are interpolated", "[path]") {
  std::vector<Waypoint> pts = {{Vec3(0, 0, 0), Vec3(1, 0, 0), 0.2}, {Vec3(0, 1, 0), Vec3(0, 0, 2), 0.4}};
  PathFollower f;
  REQUIRE(f.load(pts.data(), pts.size()) == Status::Ok);
  REQUIRE(f.set_speed(0.1) == Status::Ok);
  const PathTarget a = f.advance(5.0);  // halfway
  REQUIRE((a.target.position - Vec3(0, 0.5, 0)).norm() < 1e-12);
  REQUIRE(a.target.stream_length == Approx(0.3));
  REQUIRE(a.target.direction.norm() == Approx(1.0));
  REQUIRE((a.target.direction - Vec3(1, 0, 1).normalized()).norm() < 1e-12);
  const PathTarget b = f.advance(0.0);
  REQUIRE(b.target.position == a.target.position);
  REQUIRE_FALSE(b.finished);
  REQUIRE(f.advance(100.0).finished);
}

TEST_CASE("Bad paths are refused with the offending waypoint, keeping the old path", "[path][errors]") {
  std::vector<Waypoint> good = {{Vec3(0, 0, 0), Vec3(1, 0, 0), 0.2}, {Vec3(0, 1, 0), Vec3(1, 0, 0), 0.2}};
  PathFollower f;
  REQUIRE(f.load(good.data(), good.size()) == Status::Ok);
  std::size_t bad = 99;
  std::vector<Waypoint> nan_pt = good;
  nan_pt[1].position.x() = std::nan("");
  REQUIRE(f.load(nan_pt.data(), nan_pt.size(), &bad) == Status::NonFiniteInput);
  REQUIRE(bad == 1);
  std::vector<Waypoint> zero_dir = good;
  zero_dir[0].direction = Vec3::Zero();
  REQUIRE(f.load(zero_dir.data(), zero_dir.size(), &bad) == Status::InvalidArgument);
  REQUIRE(bad == 0);
  REQUIRE(f.load(good.data(), 1, &bad) == Status::InvalidArgument);
  REQUIRE(f.size() == 2);
  REQUIRE(f.set_speed(0.0) == Status::InvalidArgument);
  REQUIRE(f.set_speed(-1.0) == Status::InvalidArgument);
}
