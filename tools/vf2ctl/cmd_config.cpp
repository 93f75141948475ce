// vf2ctl validate | show | diff | schema — the configuration as a technician sees it.
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "cmd_common_map.hpp"
#include "command_registry.hpp"
#include "config_file.hpp"
#include "vf2/board/flash_store.hpp"
#include "vf2/tools/json_out.hpp"

namespace vf2ctl {

vf2::board::BundleValidator& bundle_validator();  // cmd_store.cpp

namespace {

// The full validation for the flash store (sign / verify / flash / status / rollback): every reader,
// every cross-section rule, and the bundle's map hash against the configuration's map.hash. The map
// file itself is checked against the bundle's hash by the store commands' --map.
void validate_bundle(const toml::table& table, const vf2::board::Bundle& bundle, vf2::config::Diagnostics& diag) {
  const std::string source = "bundle configuration";
  vf2::config::LoadResult r;
  vf2::config::load_config_table(table, source, r);
  for (auto& e : r.diagnostics.errors) diag.errors.push_back(std::move(e));
  for (auto& w : r.diagnostics.warnings) diag.warnings.push_back(std::move(w));
  const std::string& named = r.config.map_file.hash;
  if (!named.empty() && bundle.map_hash && named != "blake2b-256:" + vf2::board::to_hex(*bundle.map_hash))
    diag.errors.push_back({source, vf2::config::line_of_key(&table, "map.hash"), "map.hash", "\"" + named + "\"",
                           "differs from the bundle's map-hash blake2b-256:" + vf2::board::to_hex(*bundle.map_hash) +
                               "; the configuration was validated against another map"});
}

// {"ok", "errors": [{"file", "line", "key", "value", "message"}], "warnings": [...]}
vf2::tools::Json diagnostics_json(const vf2::config::Diagnostics& d) {
  auto list = [](const std::vector<vf2::config::Diagnostic>& v) {
    vf2::tools::Json out = vf2::tools::Json::array();
    for (const auto& e : v)
      out.push_back({{"file", e.file},
                     {"line", e.line},
                     {"key", e.key},
                     {"value", e.value},
                     {"message", e.message}});
    return out;
  };
  return {{"ok", d.ok()}, {"errors", list(d.errors)}, {"warnings", list(d.warnings)}};
}

using Loaded = Validated;
// show / diff judge the configuration alone; validate also checks it against its map.
Loaded load(const std::string& path) { return load_and_validate(path, "", false); }

int run_validate(const std::string& path, const std::string& map, bool json) {
  const Loaded l = load_and_validate(path, map);
  if (json) {
    std::printf("%s\n", vf2::tools::json_text(diagnostics_json(l.result.diagnostics)).c_str());
  } else {
    std::fputs(l.result.diagnostics.to_string().c_str(), stdout);
    std::printf("%s: %s (%zu error(s), %zu warning(s))%s\n", path.c_str(), l.result.ok() ? "valid" : "INVALID",
                l.result.diagnostics.errors.size(), l.result.diagnostics.warnings.size(),
                l.map ? (", checked against map " + l.map_path).c_str() : "");
  }
  return l.result.ok() ? kExitOk : kExitFailed;
}

int run_show(const std::string& path, bool json) {
  const Loaded l = load(path);
  if (!l.result.ok()) {
    std::fputs(l.result.diagnostics.to_string().c_str(), stderr);
    return kExitFailed;
  }
  if (json) {
    // {"<key path>": {"value": "<as written in TOML>", "default": bool}, ...} in the schema's order.
    vf2::tools::Json doc = vf2::tools::Json::object();
    for (const auto& v : l.values.values) doc[v.path] = {{"value", v.value}, {"default", v.defaulted}};
    std::printf("%s\n", vf2::tools::json_text(doc).c_str());
  } else {
    for (const auto& v : l.values.values)
      std::printf("%-48s = %s%s\n", v.path.c_str(), v.value.c_str(), v.defaulted ? "   # default" : "");
  }
  return kExitOk;
}

int run_diff(const std::string& a_path, const std::string& b_path, bool json) {
  const Loaded a = load(a_path), b = load(b_path);
  if (!a.result.ok() || !b.result.ok()) {
    std::fputs(a.result.diagnostics.to_string().c_str(), stderr);
    std::fputs(b.result.diagnostics.to_string().c_str(), stderr);
    return kExitFailed;
  }
  std::map<std::string, std::string> av, bv;
  for (const auto& v : a.values.values) av[v.path] = v.value;
  for (const auto& v : b.values.values) bv[v.path] = v.value;
  struct Change { std::string key, from, to; };
  std::vector<Change> changes;
  for (const auto& [k, v] : av) {
    auto it = bv.find(k);
    if (it == bv.end()) changes.push_back({k, v, ""});
    else if (it->second != v) changes.push_back({k, v, it->second});
  }
  for (const auto& [k, v] : bv)
    if (!av.count(k)) changes.push_back({k, "", v});
  if (json) {
    vf2::tools::Json list = vf2::tools::Json::array();
    for (const auto& c : changes) list.push_back({{"key", c.key}, {"from", c.from}, {"to", c.to}});
    const vf2::tools::Json doc{{"identical", changes.empty()}, {"changes", std::move(list)}};
    std::printf("%s\n", vf2::tools::json_text(doc).c_str());
  } else {
    for (const auto& c : changes)
      std::printf("%-48s %s -> %s\n", c.key.c_str(), c.from.empty() ? "(absent)" : c.from.c_str(),
                  c.to.empty() ? "(absent)" : c.to.c_str());
    std::printf("%zu difference(s)\n", changes.size());
  }
  return kExitOk;  // a difference is information, not a failed check
}

const Registrar config_registrar([](CLI::App& app, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  auto file = std::make_shared<std::string>();
  auto other = std::make_shared<std::string>();
  auto map = std::make_shared<std::string>();
  bundle_validator() = validate_bundle;  // the store commands run the full validation

  CLI::App* validate = app.add_subcommand("validate", "check a configuration: types, ranges and the cross-section rules");
  validate->add_option("config", *file, "configuration file")->required();
  validate->add_option("--map", *map, "check against this map file (default: the configuration's map.file, if any)");
  validate->add_flag("--json", *json, "machine-readable diagnostics");
  validate->callback([=, &exit_code] { exit_code = run_validate(*file, *map, *json); });

  CLI::App* show = app.add_subcommand("show", "the effective configuration, defaults included");
  show->add_option("config", *file, "configuration file")->required();
  show->add_flag("--json", *json, "as JSON");
  show->callback([=, &exit_code] { exit_code = run_show(*file, *json); });

  CLI::App* diff = app.add_subcommand("diff", "semantic difference between two configurations (effective values)");
  diff->add_option("a", *file, "first configuration")->required();
  diff->add_option("b", *other, "second configuration")->required();
  diff->add_flag("--json", *json, "as JSON");
  diff->callback([=, &exit_code] { exit_code = run_diff(*file, *other, *json); });

  CLI::App* schema = app.add_subcommand("schema", "the reference of every configuration key (Markdown), from the schema");
  schema->callback([&exit_code] {
    std::fputs(vf2::config::schema_markdown(vf2::config::config_schema()).c_str(), stdout);
    exit_code = kExitOk;
  });
});

}  // namespace
}  // namespace vf2ctl
