#pragma once
// The whole configuration of the controller, read from one TOML document.
#include <string>
#include <string_view>

#include "vf2/config/reader.hpp"
#include "vf2/core/robot_model.hpp"

namespace vf2::config {

struct Config {
  RobotModel robot;
};

struct LoadResult {
  Config config;
  Diagnostics diagnostics;
  [[nodiscard]] bool ok() const { return diagnostics.ok(); }
};

// Parses and checks a configuration. Never throws for bad content: every problem is a Diagnostic
// (file, line, key, value, what is allowed). `file` names the source in messages.
// `values`, when given, receives the effective value of every key (defaults included).
[[nodiscard]] LoadResult load_config(std::string_view toml_text, const std::string& file, ValueSink* values = nullptr);

// Runs every section reader against an empty document, recording every key (the schema).
[[nodiscard]] SchemaSink config_schema();

// The reference document of every key (Markdown), generated from the schema.
[[nodiscard]] std::string schema_markdown(const SchemaSink& schema);

}  // namespace vf2::config
