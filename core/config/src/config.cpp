#include "vf2/config/config.hpp"

#include "vf2/config/robot_config.hpp"

namespace vf2::config {

namespace {

// The known top-level sections; each reader consumes its own.
void read_sections(const toml::table* root, const std::string& file, Diagnostics& diag, SchemaSink* schema,
                   ValueSink* values, Config& out) {
  Section top(root, "", file, &diag, schema);
  top.set_value_sink(values);
  Section robot = top.sub({"robot", "", "the extended manipulator model (Table 3.1, (3.1)-(3.10))"});
  out.robot = read_robot(robot);  // calls robot.finish()
  {
    Section s = top.sub({"falcon", "", "the Novint Falcon haptic device (drivers/falcon)"});
    out.falcon = read_falcon(s);  // finishes its section
  }
  {
    Section s = top.sub({"robot_link", "", "the DENSO RS-232 link, vf2 line protocol v1 (drivers/denso)"});
    out.robot_link = read_robot_link(s);  // finishes its section
  }
  {
    Section s = top.sub({"safety_io", "", "the CANopen safety I/O node: e-stop chain, enable, relays (drivers/estop_can)"});
    out.safety_io = read_safety_io(s);  // finishes its section
  }
  top.finish();
}

}  // namespace

LoadResult load_config(std::string_view text, const std::string& file, ValueSink* values) {
  LoadResult r;
  auto table = parse_toml(text, file, r.diagnostics);
  if (!table) return r;
  read_sections(&*table, file, r.diagnostics, nullptr, values, r.config);
  return r;
}

SchemaSink config_schema() {
  SchemaSink sink;
  Diagnostics scratch;
  Config c;
  read_sections(nullptr, "<schema>", scratch, &sink, nullptr, c);
  return sink;
}

std::string schema_markdown(const SchemaSink& schema) {
  std::string out = "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : schema.keys) {
    if (k.type == "table") continue;
    out += "| `" + k.path + "` | " + k.type + " | " + k.unit + " | " +
           (k.default_value.empty() ? "required" : "`" + k.default_value + "`") + " | " + k.allowed + " | " + k.doc +
           " |\n";
  }
  return out;
}

}  // namespace vf2::config
