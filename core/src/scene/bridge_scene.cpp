// Init-time scene generation (allocates; never used by the control loop).
#include "vf2/core/scene/bridge_scene.hpp"

#include <cmath>
#include <stdexcept>

namespace vf2::scene {
namespace {

// splitmix64: tiny, fast, and bit-identical on every platform.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

constexpr double kRangeNoise = 0.001;  // ±1 mm along the surface normal, like a scanner's range noise

}  // namespace

double Surface::area() const {
  if (kind == Kind::Cylinder) return 2.0 * kPi * radius * u.norm();
  const double full = u.cross(v).norm();
  return full - kPi * hole_radius * hole_radius;
}

Scene& Scene::add(Surface s) {
  surfaces_.push_back(std::move(s));
  return *this;
}

Scene& Scene::rectangle(const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v) {
  Surface s;
  s.name = name;
  s.origin = origin;
  s.u = u;
  s.v = v;
  return add(s);
}

Scene& Scene::plate_with_hole(const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v,
                              const Vec3& hole_center, double hole_radius) {
  Surface s;
  s.name = name;
  s.origin = origin;
  s.u = u;
  s.v = v;
  s.hole_center = hole_center;
  s.hole_radius = hole_radius;
  return add(s);
}

Scene& Scene::plate(const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v, double thickness) {
  const Vec3 n = u.cross(v).normalized();
  rectangle(name + ".front", origin - 0.5 * thickness * n, u, v);
  return rectangle(name + ".back", origin + 0.5 * thickness * n, u, v);
}

Scene& Scene::i_beam(const std::string& name, const Vec3& start, const Vec3& axis, const Vec3& up, double length,
                     double height, double flange_width, double thickness) {
  const Vec3 a = axis.normalized() * length;
  const Vec3 z = up.normalized();
  const Vec3 across = axis.normalized().cross(z);
  plate(name + ".web", start, a, z * height, thickness);
  const Vec3 f0 = start - 0.5 * flange_width * across;
  plate(name + ".bottom_flange", f0, a, across * flange_width, thickness);
  return plate(name + ".top_flange", f0 + z * height, a, across * flange_width, thickness);
}

Scene& Scene::channel(const std::string& name, const Vec3& start, const Vec3& axis, const Vec3& up, const Vec3& open,
                      double length, double height, double flange_width, double thickness) {
  const Vec3 a = axis.normalized() * length;
  const Vec3 z = up.normalized();
  const Vec3 o = open.normalized();
  plate(name + ".web", start, a, z * height, thickness);
  plate(name + ".bottom_flange", start, a, o * flange_width, thickness);
  return plate(name + ".top_flange", start + z * height, a, o * flange_width, thickness);
}

Scene& Scene::pipe(const std::string& name, const Vec3& start, const Vec3& axis_vector, double radius) {
  Surface s;
  s.kind = Surface::Kind::Cylinder;
  s.name = name;
  s.origin = start;
  s.u = axis_vector;
  s.radius = radius;
  return add(s);
}

Scene& Scene::set_material(const std::string& prefix, field::MaterialClass c) {
  for (Surface& s : surfaces_)
    if (s.name.compare(0, prefix.size(), prefix) == 0) s.material = c;
  return *this;
}

double Scene::area() const {
  double a = 0.0;
  for (const auto& s : surfaces_) a += s.area();
  return a;
}

std::vector<MapPoint> Scene::sample(std::size_t count, std::uint64_t seed) const {
  std::vector<field::MaterialClass> classes;
  return sample(count, seed, classes);
}

std::vector<MapPoint> Scene::sample(std::size_t count, std::uint64_t seed, std::vector<field::MaterialClass>& classes) const {
  std::vector<MapPoint> out;
  out.reserve(count);
  classes.clear();
  classes.reserve(count);
  const double total = area();
  if (surfaces_.empty() || !(total > 0.0)) return out;
  SplitMix64 rng{seed};
  // Split `count` by area (largest remainder, deterministic order).
  std::vector<std::size_t> n(surfaces_.size());
  std::size_t given = 0;
  for (std::size_t i = 0; i < surfaces_.size(); ++i) {
    n[i] = static_cast<std::size_t>(std::floor(static_cast<double>(count) * surfaces_[i].area() / total));
    given += n[i];
  }
  for (std::size_t i = 0; given < count; i = (i + 1) % surfaces_.size(), ++given) ++n[i];
  for (std::size_t i = 0; i < surfaces_.size(); ++i) {
    const Surface& s = surfaces_[i];
    for (std::size_t k = 0; k < n[i]; ++k) {
      Vec3 p;
      if (s.kind == Surface::Kind::Cylinder) {
        const Vec3 ax = s.u.normalized();
        const Vec3 e1 = (std::abs(ax.z()) < 0.9 ? ax.cross(Vec3::UnitZ()) : ax.cross(Vec3::UnitX())).normalized();
        const Vec3 e2 = ax.cross(e1);
        const double t = rng.uniform();
        const double phi = 2.0 * kPi * rng.uniform();
        const double r = s.radius + kRangeNoise * (2.0 * rng.uniform() - 1.0);
        p = s.origin + t * s.u + r * (std::cos(phi) * e1 + std::sin(phi) * e2);
      } else {
        const Vec3 normal = s.u.cross(s.v).normalized();
        // Rejection for the hole; bounded (the hole never covers more than π/4 of a plate).
        for (int attempt = 0; attempt < 1000; ++attempt) {
          p = s.origin + rng.uniform() * s.u + rng.uniform() * s.v;
          if (s.hole_radius <= 0.0 || (p - s.hole_center).norm() > s.hole_radius) break;
        }
        p += kRangeNoise * (2.0 * rng.uniform() - 1.0) * normal;
      }
      out.push_back(p.cast<float>());
      classes.push_back(s.material);
    }
  }
  return out;
}

Scene default_bridge_scene(const BridgeLayout& l) {
  Scene s;
  const double t = 0.012;  // 12 mm steel plate
  // Deck underside, 4 × 4 m over the work area.
  s.rectangle("ceiling", Vec3(-1.5, -2.0, l.ceiling_z), Vec3(4.0, 0.0, 0.0), Vec3(0.0, 4.0, 0.0));
  // I-beam girder along y: web face toward the robot at beam_web_x, bottom flange 300 mm wide.
  const double beam_h = l.ceiling_z - l.beam_bottom_z;
  s.i_beam("i_beam", Vec3(l.beam_web_x + 0.5 * t, -2.0, l.beam_bottom_z), Vec3::UnitY(), Vec3::UnitZ(), 4.0, beam_h,
           0.30, t);
  // Channel section with flanges along x on the right, opening toward the robot (+y), 300 mm deep.
  s.channel("channel", Vec3(-1.0, l.channel_y, l.ceiling_z - 0.30), Vec3::UnitX(), Vec3::UnitZ(), Vec3::UnitY(),
            2.0, 0.30, 0.10, t);
  // A service pipe across the path in front of the web.
  s.pipe("pipe", Vec3(l.pipe_x, -1.5, l.pipe_z), Vec3(0.0, 3.0, 0.0), l.pipe_radius);
  // A wall (pier face) on the left.
  s.rectangle("wall", Vec3(-1.5, l.wall_y, -0.2), Vec3(3.5, 0.0, 0.0), Vec3(0.0, 0.0, l.ceiling_z + 0.2));
  // A 1.2 × 1.0 m plate with a 300 mm hole behind the robot (Fig. 3.24).
  const Vec3 o = l.plate_center - Vec3(0.0, 0.6, 0.5);
  s.plate_with_hole("plate_with_hole", o, Vec3(0.0, 1.2, 0.0), Vec3(0.0, 0.0, 1.0), l.plate_center,
                    l.plate_hole_radius);
  s.set_material("i_beam.web.front", field::MaterialClass::Blast);
  return s;
}

Scene& add_restricted_panel(Scene& scene, const RestrictedPanel& p, const BridgeLayout& l) {
  if (!(p.y_max > p.y_min) || !(p.z_max > p.z_min) || !(p.thickness > 0.0))
    throw std::invalid_argument("restricted panel: expected y_max > y_min, z_max > z_min and a thickness > 0");
  // Centre plane half a thickness + 1 mm in front of the web face (toward the robot, −x).
  const Vec3 origin(l.beam_web_x - 0.001 - 0.5 * p.thickness, p.y_min, p.z_min);
  scene.plate("restricted_panel", origin, Vec3(0.0, p.y_max - p.y_min, 0.0), Vec3(0.0, 0.0, p.z_max - p.z_min), p.thickness);
  return scene.set_material("restricted_panel", field::MaterialClass::Restricted);
}

std::vector<MapPoint> default_bridge_cloud(std::size_t count, std::uint64_t seed) {
  return default_bridge_scene().sample(count, seed);
}

}  // namespace vf2::scene
