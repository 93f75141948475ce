#include "vf2/hil/faults_config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "vf2/hil/sim_world.hpp"
#include "vf2/config/validate.hpp"

namespace vf2::hil::faults {

using namespace vf2;

CampaignConfig load_campaign_config(const std::string& path, const std::vector<MapPoint>& cloud) {
  CampaignConfig out;
  out.source = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    out.read_error = "cannot open " + path;
    return out;
  }
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    out.read_error = "cannot read " + path;
    return out;
  }
  config::LoadResult loaded = config::load_config(text.str(), path);
  // The rules against the map's contents: the campaign's map is the generated bridge scene.
  config::MapSummary map;
  map.source = "the generated bridge scene (" + std::to_string(cloud.size()) + " points)";
  map.point_count = cloud.size();
  if (!cloud.empty()) {
    map.bounds_min = map.bounds_max = cloud.front().cast<double>();
    for (const MapPoint& p : cloud) {
      map.bounds_min = map.bounds_min.cwiseMin(p.cast<double>());
      map.bounds_max = map.bounds_max.cwiseMax(p.cast<double>());
    }
  }
  // No root table here (load_config keeps it to itself): map-rule messages carry the key, not its line.
  config::validate_against_map(loaded.config, nullptr, path, loaded.diagnostics, map);
  out.diagnostics = loaded.diagnostics;
  out.ok = loaded.ok();
  if (out.ok) {
    out.params = runtime::app_params_from(loaded.config);
    // The start pose is not part of a configuration (the daemon starts from the measured joints); the sim
    // board starts where its scenarios do.
    out.params.controller.q_initial = hil::default_app_params().controller.q_initial;
  }
  return out;
}

std::string default_sim_config_path() {
  for (const char* dir : {VF2HIL_CONFIG_DIR, VF2HIL_INSTALLED_CONFIG_DIR}) {
    const auto p = std::filesystem::path(dir) / "sim.toml";
    if (std::filesystem::exists(p)) return p.string();
  }
  return {};
}

}  // namespace vf2::hil::faults
