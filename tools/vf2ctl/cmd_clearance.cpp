// vf2ctl clearance: per-link nearest obstacle distance and points at a pose and map — the
// commissioning check "does the configured robot, at this pose, sit where the scan says it does?".
//
// For every capsule of [capsules] (the links' bounding volumes), the capsule axis is placed with the
// forward kinematics of the configured model at q, and the nearest map point is found exactly over
// every point of the map file (tool time: no index, no radius limit). Clearance = distance from the
// point to the axis minus the capsule radius: the d0 of (3.50)–(3.53), negative when the point is inside
// D_min. Exit 0 when every environment capsule's clearance ≥ --min-mm; 1 when one is below (or the
// configuration / map / pose is refused); 2 usage.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cmd_common_map.hpp"
#include "command_registry.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/field/geometry.hpp"
#include "vf2/tools/json_out.hpp"

namespace vf2ctl {
namespace {

struct ClearanceArgs {
  std::string config;
  std::string map;
  std::vector<double> q;  // q1..q6 in degrees, q7 in mm (the units of [robot.joints])
  double min_mm = 0.0;
  bool json = false;
};

struct LinkClearance {
  std::string name;
  int link = 0;
  bool environment = true;
  double radius = 0.0;
  double clearance = std::numeric_limits<double>::infinity();
  vf2::Vec3 obstacle = vf2::Vec3::Zero();  // nearest map point
  vf2::Vec3 surface = vf2::Vec3::Zero();   // the capsule surface point nearest to it
  bool found = false;
};

std::string mm3(const vf2::Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.1f, %.1f, %.1f]", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return buf;
}

int run_clearance(const ClearanceArgs& a) {
  const Validated v = a.config.empty() ? Validated{} : load_and_validate(a.config, a.map);
  vf2::config::Config cfg = v.result.config;  // empty --config: the built-in defaults (thesis robot)
  if (a.config.empty()) cfg = vf2::config::load_config("", "<built-in default>").config;
  std::fputs(v.result.diagnostics.to_string().c_str(), stderr);
  if (!v.result.ok()) {
    std::fprintf(stderr, "vf2ctl clearance: %s is invalid; nothing measured\n", a.config.c_str());
    return kExitFailed;
  }
  std::optional<vf2::board::MapFile> map = v.map;
  if (!map) {
    if (a.map.empty()) {
      std::fprintf(stderr, "vf2ctl clearance: no map: give --map FILE or name [map] file in the configuration\n");
      return kExitUsage;
    }
    try {
      map = vf2::board::read_map_file(a.map);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vf2ctl clearance: %s\n", e.what());
      return kExitFailed;
    }
  }
  // The pose, in the configuration's units, checked against its joint limits.
  vf2::JointVec q;
  for (std::size_t j = 0; j < vf2::kJoints; ++j) {
    const auto& spec = cfg.robot.joints[j];
    const bool rev = spec.type == vf2::JointType::Revolute;
    q[static_cast<Eigen::Index>(j)] = a.q[j] * (rev ? vf2::kDegToRad : vf2::kMmToM);
    if (!(q[static_cast<Eigen::Index>(j)] >= spec.min - 1e-12 && q[static_cast<Eigen::Index>(j)] <= spec.max + 1e-12)) {
      const double u = rev ? vf2::kDegToRad : vf2::kMmToM;
      std::fprintf(stderr, "vf2ctl clearance: q%zu = %g %s is outside the joint limits [%g, %g] %s\n", j + 1, a.q[j],
                   rev ? "deg" : "mm", spec.min / u, spec.max / u, rev ? "deg" : "mm");
      return kExitFailed;
    }
  }
  vf2::ControllerConfig cc;
  cc.model = cfg.robot;
  cc.capsules = cfg.capsules;
  cc.platform = cfg.platform;
  cc.vf2 = cfg.vf2.params;
  std::unique_ptr<vf2::Controller> ctl;
  try {
    ctl = std::make_unique<vf2::Controller>(cc);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vf2ctl clearance: the controller refuses the configuration: %s\n", e.what());
    return kExitFailed;
  }
  if (ctl->reset(q) != vf2::Status::Ok) {
    std::fprintf(stderr, "vf2ctl clearance: the pose is refused by the kinematics\n");
    return kExitFailed;
  }
  std::vector<LinkClearance> out;
  for (int k = 0; k < cfg.capsules.count; ++k) {
    const auto& spec = cfg.capsules.capsules[static_cast<std::size_t>(k)];
    LinkClearance c;
    c.name = spec.name.data();
    c.link = spec.link;
    c.environment = spec.environment;
    c.radius = spec.radius;
    vf2::Vec3 pa, pb;
    ctl->capsule_axis(k, pa, pb);
    double best = std::numeric_limits<double>::infinity();
    vf2::Vec3 best_axis = pa;
    for (const vf2::MapPoint& mp : map->points) {
      const vf2::Vec3 p = mp.cast<double>();
      const vf2::field::PointSegment ps = vf2::field::closest_point_segment(p, pa, pb);
      const double d = (p - ps.point).norm();
      if (d < best) {
        best = d;
        c.obstacle = p;
        best_axis = ps.point;
      }
    }
    if (std::isfinite(best)) {
      c.found = true;
      c.clearance = best - spec.radius;
      const vf2::Vec3 dir = best > 0.0 ? vf2::Vec3((c.obstacle - best_axis) / best) : vf2::Vec3::UnitZ();
      c.surface = best_axis + dir * spec.radius;
    }
    out.push_back(c);
  }
  bool pass = true;
  for (const auto& c : out)
    if (c.environment && c.found && c.clearance * 1e3 < a.min_mm) pass = false;
  if (a.json) {
    // Millimetres to 1 µm (clearance), 0.1 mm (points, radius): the resolution of the text table too.
    auto mm = [](const vf2::Vec3& p) {
      return vf2::tools::Json::array({vf2::tools::rounded(p.x() * 1e3, 1), vf2::tools::rounded(p.y() * 1e3, 1),
                                      vf2::tools::rounded(p.z() * 1e3, 1)});
    };
    vf2::tools::Json links = vf2::tools::Json::array();
    for (const auto& c : out) {
      vf2::tools::Json l{{"capsule", c.name},
                         {"link", c.link},
                         {"environment", c.environment},
                         {"radius_mm", vf2::tools::rounded(c.radius * 1e3, 1)}};
      l["clearance_mm"] = c.found ? vf2::tools::Json(vf2::tools::rounded(c.clearance * 1e3, 3)) : nullptr;
      l["obstacle_mm"] = c.found ? mm(c.obstacle) : nullptr;
      l["link_point_mm"] = c.found ? mm(c.surface) : nullptr;
      links.push_back(std::move(l));
    }
    const vf2::tools::Json doc{{"ok", pass},
                               {"min_mm", a.min_mm},
                               {"map_points", map->points.size()},
                               {"links", std::move(links)}};
    std::printf("%s\n", vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("%-14s %4s %9s %12s  %-28s %-28s\n", "capsule", "link", "radius", "clearance", "nearest obstacle [mm]",
                "link surface point [mm]");
    for (const auto& c : out) {
      if (!c.found) {
        std::printf("%-14s %4d %6.1f mm %12s\n", c.name.c_str(), c.link, c.radius * 1e3, "(empty map)");
        continue;
      }
      std::printf("%-14s %4d %6.1f mm %9.1f mm  %-28s %-28s%s%s\n", c.name.c_str(), c.link, c.radius * 1e3,
                  c.clearance * 1e3, mm3(c.obstacle).c_str(), mm3(c.surface).c_str(),
                  c.environment ? "" : "  (not repelled by the map)",
                  c.environment && c.clearance * 1e3 < a.min_mm ? "  BELOW MINIMUM" : "");
    }
    // The real minimum and where, then the threshold it is judged against (never the threshold as if measured).
    const LinkClearance* nearest = nullptr;
    for (const auto& c : out)
      if (c.environment && c.found && (nearest == nullptr || c.clearance < nearest->clearance)) nearest = &c;
    if (nearest == nullptr)
      std::printf("%s: no environment capsule measured (nothing in the map, or no capsule repelled by it; %zu map points)\n",
                  pass ? "OK" : "FAILED", map->points.size());
    else
      std::printf("%s: minimum clearance %.1f mm (%s, link %d); threshold --min-mm %s mm: %s (%zu map points)\n",
                  pass ? "OK" : "FAILED", nearest->clearance * 1e3, nearest->name.c_str(), nearest->link,
                  vf2::config::echo_number(a.min_mm).c_str(),
                  pass ? "every environment capsule is at least that clear" : "an environment capsule is closer",
                  map->points.size());
  }
  return pass ? kExitOk : kExitFailed;
}

const Registrar clearance_registrar([](CLI::App& app, int& exit_code) {
  auto a = std::make_shared<ClearanceArgs>();
  CLI::App* c = app.add_subcommand(
      "clearance", "per-link nearest obstacle distance and points at a pose and map (commissioning check)");
  c->add_option("--config", a->config, "configuration file (default: the built-in thesis robot)");
  c->add_option("--map", a->map, "vf2 map file (default: the configuration's map.file)");
  c->add_option("--min-mm", a->min_mm, "fail (exit 1) when an environment capsule is closer than this [mm]");
  c->add_flag("--json", a->json, "as JSON");
  c->add_option("q", a->q, "the pose: q1..q6 [deg], q7 [mm] (the units of [robot.joints])")->required()->expected(7);
  c->callback([a, &exit_code] { exit_code = run_clearance(*a); });
});

}  // namespace
}  // namespace vf2ctl
