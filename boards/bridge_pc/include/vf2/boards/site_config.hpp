#pragma once
// What the bridge PC may run, and with which map (#15 points 1 and 2).
//
// The site runs a configuration bundle from the A/B flash store, signed by the trusted key; its map is
// loaded only through the bundle's signed map hash (board::load_map_for), so another scan, a corrupted
// copy or a map the TOML leaves unpinned ([map] hash = "") is refused. `--config FILE` (an unsigned
// TOML) is refused unless the explicit development override is given; then the run is marked as such
// (log, status line, summary) and the blast valve stays disabled.
#include <optional>
#include <string>
#include <vector>

#include "vf2/board/bundle.hpp"
#include "vf2/board/file_system.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/config/config.hpp"

namespace vf2::boards {

struct SiteRequest {
  std::string config_file;          // --config FILE (unsigned)
  bool development_override = false;  // --dev-unsigned-config: allow config_file on a test bench
  std::string store_dir;            // --store DIR (the flash store)
  std::string pubkey_path;          // --pubkey FILE (the trusted Ed25519 key)
};

struct SiteConfig {
  std::string config_text;
  std::string config_name;             // for messages
  std::optional<board::Bundle> bundle;  // the signed bundle (store); empty under the development override
  bool development_override = false;
  std::vector<std::string> warnings;   // e.g. running the last-known-good slot
};

// The configuration to run, or nullopt with `error` saying what was refused and why.
[[nodiscard]] std::optional<SiteConfig> resolve_site_config(board::FileSystem& fs, const SiteRequest& req,
                                                            std::string& error);

// The map for this configuration. From a bundle: load_map_for (the signed hash; the TOML's own [map]
// hash, when set, must agree with it). Under the development override: the TOML's [map] hash when set.
// Throws std::runtime_error (or board::MapFormatError) saying what and why.
[[nodiscard]] board::MapFile load_site_map(const SiteConfig& site, const config::Config& cfg, const std::string& map_path);

}  // namespace vf2::boards
