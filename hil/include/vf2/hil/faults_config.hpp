#pragma once
// The configuration a reliability campaign runs with, through the same validator as `vf2ctl validate`
// and the daemon: load_config (types, ranges and the cross-section rules of validate.hpp, among them the
// no-penetration constraint (4.36)) plus the rules against the map the campaign uses (capacities, voxel
// bounds). A configuration with any error is refused before a world is built — no motion at all.
#include <string>
#include <vector>

#include "vf2/config/config.hpp"
#include "vf2/runtime/control_app.hpp"

namespace vf2::hil::faults {

struct CampaignConfig {
  bool ok = false;                   // false: refused (read error or validator errors); params unusable
  std::string source;                // the file
  std::string read_error;            // non-empty when the file could not be read
  vf2::config::Diagnostics diagnostics;
  vf2::runtime::AppParams params{};  // app_params_from(config), with the sim board's start pose
};

// Reads and validates `path` against `cloud` (the map the campaign will load). Never throws.
[[nodiscard]] CampaignConfig load_campaign_config(const std::string& path, const std::vector<vf2::MapPoint>& cloud);

// The repository's simulator configuration (config/sim.toml of the source tree, else the installed copy);
// empty if neither exists.
[[nodiscard]] std::string default_sim_config_path();

}  // namespace vf2::hil::faults
