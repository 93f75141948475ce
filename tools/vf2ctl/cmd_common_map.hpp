#pragma once
// Shared by `validate`, `clearance` and the flash-store validator: which map a configuration uses and
// what the validator needs to know of it.
#include <optional>
#include <string>

#include "vf2/board/map_file.hpp"
#include "vf2/config/config.hpp"
#include "vf2/config/validate.hpp"

namespace vf2ctl {

// The map file to use: `override_path` if given, else the configuration's map.file resolved against
// the configuration file's directory (a relative name means "next to the configuration"); "" = none.
[[nodiscard]] std::string resolve_map_path(const vf2::config::Config& c, const std::string& config_path,
                                           const std::string& override_path);

[[nodiscard]] vf2::config::MapSummary summarize(const vf2::board::MapFile& m, const std::string& source);

// Loads a configuration and validates it, against its map when one is named or given. Map problems
// (unreadable, malformed) become errors naming the file. Returns the diagnostics and the config.
struct Validated {
  vf2::config::LoadResult result;
  vf2::config::ValueSink values;
  std::optional<vf2::board::MapFile> map;
  std::string map_path;
};
[[nodiscard]] Validated load_and_validate(const std::string& config_path, const std::string& map_override,
                                          bool check_map = true);

}  // namespace vf2ctl
