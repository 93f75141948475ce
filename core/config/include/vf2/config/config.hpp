#pragma once
// The whole configuration of the controller, read from one TOML document.
#include <string>
#include <string_view>

#include "vf2/config/falcon_config.hpp"
#include "vf2/config/field_config.hpp"
#include "vf2/config/haptic_config.hpp"
#include "vf2/config/reader.hpp"
#include "vf2/config/robot_link_config.hpp"
#include "vf2/config/safety_io_config.hpp"
#include "vf2/config/system_config.hpp"
#include "vf2/core/robot_model.hpp"

namespace vf2::config {

// Every section; an absent section takes its defaults (the thesis's values where it gives them).
struct Config {
  RobotModel robot;
  field::CapsuleSet capsules{};
  field::PlatformSpec platform{};
  Vf2Config vf2{};
  field::MapConfig map{};
  MapFileConfig map_file{};
  RestrictedConfig restricted{};
  CoverageConfig coverage{};
  HapticConfig haptic{};
  WorkspaceConfig workspace{};
  HfscConfig hfsc{};
  OperatorModelConfig operator_model{};
  FalconConfig falcon;
  RobotLinkConfig robot_link;
  SafetyIoConfig safety_io;
  SafetyConfig safety{};
  BoardConfig board{};
  TelemetryConfig telemetry{};
  ViewerConfig viewer{};
};

struct LoadResult {
  Config config;
  Diagnostics diagnostics;
  [[nodiscard]] bool ok() const { return diagnostics.ok(); }
};

// Parses and checks a configuration: types and ranges (the section readers), then the cross-section
// rules of validate.hpp (thesis constraints; errors and warnings). Never throws for bad content: every problem is a Diagnostic
// (file, line, key, value, what is allowed). `file` names the source in messages.
// `values`, when given, receives the effective value of every key (defaults included).
[[nodiscard]] LoadResult load_config(std::string_view toml_text, const std::string& file, ValueSink* values = nullptr);

// The same, on an already parsed document (the flash store's validator).
void load_config_table(const toml::table& root, const std::string& file, LoadResult& out, ValueSink* values = nullptr);

// Runs every section reader against an empty document, recording every key (the schema).
[[nodiscard]] SchemaSink config_schema();

// The reference document of every key (Markdown), generated from the schema.
[[nodiscard]] std::string schema_markdown(const SchemaSink& schema);

}  // namespace vf2::config
