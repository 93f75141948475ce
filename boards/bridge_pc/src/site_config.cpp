#include "vf2/boards/site_config.hpp"

#include <stdexcept>

#include "vf2/board/content_hash.hpp"
#include "vf2/board/flash_store.hpp"

namespace vf2::boards {

std::optional<SiteConfig> resolve_site_config(board::FileSystem& fs, const SiteRequest& req, std::string& error) {
  if (!req.config_file.empty() && !req.store_dir.empty()) {
    error = "--config and --store both given: the bridge PC runs one configuration (the store's signed bundle)";
    return std::nullopt;
  }
  if (!req.config_file.empty()) {
    if (!req.development_override) {
      error = "--config " + req.config_file +
              " is an unsigned configuration: refused on the bridge PC, which runs only bundles signed by the "
              "trusted key (vf2ctl sign + vf2ctl flash, then --store DIR). For a test bench without blasting "
              "add --dev-unsigned-config (the blast valve then stays disabled)";
      return std::nullopt;
    }
    std::optional<std::string> text;
    try {
      text = fs.read(req.config_file);
    } catch (const std::exception& e) {
      error = std::string("cannot read ") + e.what();
      return std::nullopt;
    }
    if (!text) {
      error = "cannot read " + req.config_file + ": no such file";
      return std::nullopt;
    }
    SiteConfig s;
    s.config_text = std::move(*text);
    s.config_name = req.config_file;
    s.development_override = true;
    return s;
  }
  if (req.store_dir.empty()) {
    error = "--board bridge_pc needs --store DIR (or, on a test bench, --config FILE --dev-unsigned-config)";
    return std::nullopt;
  }
  board::SignaturePolicy policy;
  policy.require_signature = true;
  try {
    policy.trusted_key = board::read_public_key_file(req.pubkey_path);
  } catch (const std::exception& e) {
    error = std::string("the trusted key: ") + e.what() + ": without it no bundle can be accepted";
    return std::nullopt;
  }
  board::FlashStore store(fs, req.store_dir, policy);
  const board::LoadReport rep = store.load_active();
  if (!rep.bundle) {
    error = "store " + req.store_dir + " has no valid configuration: refusing to arm";
    for (const auto& e : rep.errors) error += "\n  " + e;
    return std::nullopt;
  }
  SiteConfig s;
  s.config_text = rep.bundle->config_toml;
  s.config_name = req.store_dir + " (slot " + (rep.slot ? to_string(*rep.slot) : "?") + ", bundle " +
                  rep.bundle->content_id().substr(0, 16) + ")";
  s.bundle = rep.bundle;
  if (rep.fell_back) {
    s.warnings.push_back("the active slot is invalid; running the LAST-KNOWN-GOOD configuration");
    for (const auto& e : rep.errors) s.warnings.push_back(e);
  }
  for (const auto& w : rep.warnings) s.warnings.push_back(w);
  return s;
}

board::MapFile load_site_map(const SiteConfig& site, const config::Config& cfg, const std::string& map_path) {
  const std::string& pinned = cfg.map_file.hash;  // "blake2b-256:<hex>" or "" (not pinned)
  if (site.bundle) {
    // The signed hash decides; an empty [map] hash in the TOML cannot weaken it.
    if (site.bundle->map_hash && !pinned.empty() && pinned != "blake2b-256:" + board::to_hex(*site.bundle->map_hash))
      throw std::runtime_error("the configuration's [map] hash " + pinned + " differs from the bundle's signed map hash blake2b-256:" +
                               board::to_hex(*site.bundle->map_hash) + ": the bundle is inconsistent; re-sign it");
    return board::load_map_for(*site.bundle, map_path);
  }
  board::MapFile mf = board::read_map_file(map_path);
  const std::string actual = "blake2b-256:" + board::to_hex(mf.hash);
  if (!pinned.empty() && pinned != actual)
    throw std::runtime_error(map_path + ": content hash " + actual + " differs from the configuration's [map] hash " + pinned +
                             "; refusing the map");
  return mf;
}

}  // namespace vf2::boards
