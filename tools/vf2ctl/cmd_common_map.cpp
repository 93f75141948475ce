#include "cmd_common_map.hpp"

#include "config_file.hpp"
#include "vf2/board/content_hash.hpp"

namespace vf2ctl {

std::string resolve_map_path(const vf2::config::Config& c, const std::string& config_path,
                             const std::string& override_path) {
  if (!override_path.empty()) return override_path;
  const std::string& f = c.map_file.file;
  if (f.empty() || f.front() == '/') return f;
  const auto slash = config_path.rfind('/');
  return slash == std::string::npos ? f : config_path.substr(0, slash + 1) + f;
}

vf2::config::MapSummary summarize(const vf2::board::MapFile& m, const std::string& source) {
  vf2::config::MapSummary s;
  s.source = source;
  s.point_count = m.points.size();
  s.bounds_min = m.bounds_min.cast<double>();
  s.bounds_max = m.bounds_max.cast<double>();
  s.hash = "blake2b-256:" + vf2::board::to_hex(m.hash);
  return s;
}

Validated load_and_validate(const std::string& config_path, const std::string& map_override, bool check_map) {
  Validated v;
  std::string error;
  const auto text = read_text_file(config_path, error);
  if (!text) {
    v.result.diagnostics.errors.push_back({config_path, 0, "", "", error});
    return v;
  }
  auto& d = v.result.diagnostics;
  const auto table = vf2::config::parse_toml(*text, config_path, d);
  if (!table) return v;
  vf2::config::load_config_table(*table, config_path, v.result, &v.values);  // readers + map-free rules
  if (!v.result.ok() || !check_map) return v;
  v.map_path = resolve_map_path(v.result.config, config_path, map_override);
  if (v.map_path.empty()) return v;
  try {
    v.map = vf2::board::read_map_file(v.map_path);
  } catch (const std::exception& e) {
    const bool named = map_override.empty();
    d.errors.push_back({config_path, named ? vf2::config::line_of_key(&*table, "map.file") : 0, named ? "map.file" : "",
                        named ? "\"" + v.result.config.map_file.file + "\"" : "",
                        std::string("the map cannot be used: ") + e.what()});
    return v;
  }
  vf2::config::validate_against_map(v.result.config, &*table, config_path, d, summarize(*v.map, v.map_path));
  return v;
}

}  // namespace vf2ctl
