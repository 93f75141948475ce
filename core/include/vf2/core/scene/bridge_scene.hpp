#pragma once
// Procedural steel-bridge scenes for tests, the benchmark and the tools: surfaces sampled uniformly by
// area like a laser scan (with ±1 mm range noise along the normal), seeded and deterministic (own
// splitmix64 generator, no <random> distributions whose output differs between standard libraries).
//
// INIT-TIME CODE: it allocates (std::vector). Never call it from the control loop.
//
// Frame: the robot base frame (m), z up, the arm working toward +x. Element sizes follow the thesis
// figures (Fig. 3.15–3.20, 3.24, 3.26–3.29, 4.15): an I-beam girder with a 600 × 300 mm blasting area on
// its web, the deck underside (ceiling), a channel section with flanges, a pipe across the path, a wall
// and a plate with a hole.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vf2/core/field/material.hpp"
#include "vf2/core/types.hpp"

namespace vf2::scene {

// A sampled surface patch: origin + s·u + t·v, s, t ∈ [0, 1] (a rectangle), optionally with a circular
// hole (centre in (s, t) · (|u|, |v|) metres from the origin), or a cylinder (axis origin → origin + u,
// radius `radius`).
struct Surface {
  enum class Kind : std::uint8_t { Rectangle, Cylinder };
  Kind kind = Kind::Rectangle;
  Vec3 origin = Vec3::Zero();
  Vec3 u = Vec3::UnitX();
  Vec3 v = Vec3::UnitY();
  double radius = 0.0;        // cylinder radius
  double hole_radius = 0.0;   // rectangle: 0 = no hole
  Vec3 hole_center = Vec3::Zero();  // world position of the hole's centre (in the plane)
  std::string name;
  field::MaterialClass material = field::MaterialClass::Structure;  // what a classifier would call it
  [[nodiscard]] double area() const;
};

class Scene {
 public:
  Scene& add(Surface s);
  Scene& rectangle(const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v);
  Scene& plate_with_hole(const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v,
                         const Vec3& hole_center, double hole_radius);
  // Flat plate of thickness t: both faces (a scanner sees both sides of a thin plate in a bridge).
  Scene& plate(const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v, double thickness);
  // I-beam along `axis` (unit) from `start`, length L: web in the plane spanned by axis and `up` of height
  // h, flanges of width w (across, ⟂ axis and up) at both ends of the web, plate thickness t.
  Scene& i_beam(const std::string& name, const Vec3& start, const Vec3& axis, const Vec3& up, double length,
                double height, double flange_width, double thickness);
  // Channel (C) section: web of height h, two flanges of width w on the `open` side only.
  Scene& channel(const std::string& name, const Vec3& start, const Vec3& axis, const Vec3& up, const Vec3& open,
                 double length, double height, double flange_width, double thickness);
  Scene& pipe(const std::string& name, const Vec3& start, const Vec3& axis_vector, double radius);
  // Sets the material of every surface whose name starts with `prefix` (e.g. "i_beam.web.front").
  Scene& set_material(const std::string& prefix, field::MaterialClass c);

  [[nodiscard]] double area() const;
  [[nodiscard]] const std::vector<Surface>& surfaces() const { return surfaces_; }
  // Exactly `count` points, split over the surfaces by area; same (scene, count, seed) → same points.
  [[nodiscard]] std::vector<MapPoint> sample(std::size_t count, std::uint64_t seed) const;
  // The same points, and each point's surface material in `classes` (one per point).
  [[nodiscard]] std::vector<MapPoint> sample(std::size_t count, std::uint64_t seed,
                                            std::vector<field::MaterialClass>& classes) const;

 private:
  std::vector<Surface> surfaces_;
};

inline constexpr std::size_t kThesisCloudPoints = 92'841;  // §4.4.3

// Where the default scene puts its elements (for scenario tests that aim at them). The layout is placed around
// the arm's reach: when the shoulder was corrected (core/README.md, J2 475 mm up and 180 mm forward instead of
// 655 mm up on the J1 axis) every element moved with the distal links that reach it — 180 mm down and 180 mm
// outward along the arm's heading toward it (+x for the web, the pipe and the deck, +y for the wall on the left,
// −y for the channel on the right, −x for the plate behind) — so each keeps its place relative to the arm:
// e.g. the deck 15 mm above the flange fully extended upwards (1,405 mm), the pipe 211 mm below the parked nozzle.
struct BridgeLayout {
  double ceiling_z = 1.42;           // deck underside
  double beam_web_x = 1.23;          // I-beam web face toward the robot (girder along y)
  double beam_bottom_z = 0.62;       // bottom flange (web 800 mm high)
  Vec3 raster_center = Vec3(1.23, 0.0, 0.92);  // centre of the 600 × 300 mm blasting area on the web
  double pipe_x = 0.98, pipe_z = 0.44, pipe_radius = 0.05;  // a pipe across, below the nozzle's path
  double wall_y = 1.48;              // wall (pier face) on the robot's left
  double channel_y = -1.38;          // channel section on the right, under the deck
  Vec3 plate_center = Vec3(-1.08, 0.0, 0.62);  // plate with a 300 mm hole behind the robot
  double plate_hole_radius = 0.15;
};
// Materials: the I-beam web's face toward the robot is `blast` (the work, Fig. 3.27's area), every other
// surface `structure`.
[[nodiscard]] Scene default_bridge_scene(const BridgeLayout& layout = {});

// A plywood panel fixed on the I-beam web (§3.2: a surface the stream must never hit), `restricted`: a
// plate of `thickness` whose back face lies 1 mm in front of the web face (x = beam_web_x), spanning
// y ∈ [y_min, y_max], z ∈ [z_min, z_max]. The default sits 100 mm to the +y side of the 600 × 300 mm
// blasting area (which spans y ∈ [−0.3, 0.3]).
struct RestrictedPanel {
  double y_min = 0.40, y_max = 0.80;
  double z_min = 0.72, z_max = 1.12;
  double thickness = 0.018;  // m, 18 mm plywood
};
Scene& add_restricted_panel(Scene& scene, const RestrictedPanel& panel, const BridgeLayout& layout = {});
[[nodiscard]] std::vector<MapPoint> default_bridge_cloud(std::size_t count = kThesisCloudPoints,
                                                         std::uint64_t seed = 1);

}  // namespace vf2::scene
