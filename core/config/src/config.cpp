#include "vf2/config/config.hpp"

#include "vf2/config/robot_config.hpp"
#include "vf2/config/validate.hpp"

namespace vf2::config {

namespace {

// The known top-level sections; each reader consumes (and finishes) its own. Order matters only where
// a reader needs another's result: [capsules] needs the robot model.
void read_sections(const toml::table* root, const std::string& file, Diagnostics& diag, SchemaSink* schema,
                   ValueSink* values, Config& out) {
  Section top(root, "", file, &diag, schema);
  top.set_value_sink(values);
  Section robot = top.sub({"robot", "", "the extended manipulator model (Table 3.1, (3.1)-(3.10))"});
  out.robot = read_robot(robot);  // calls robot.finish()
  {
    Section s = top.sub({"capsules", "", "bounding volumes of the links, self-collision pairs (3.37)-(3.66)"});
    out.capsules = read_capsules(s, out.robot);
  }
  {
    Section s = top.sub({"platform", "", "the mobile platform's repulsive field (3.67)-(3.71)"});
    out.platform = read_platform(s);
  }
  {
    Section s = top.sub({"vf2", "", "VF² gains, field depth Er and nearest-point method (3.28)-(3.59)"});
    out.vf2 = read_vf2(s);
  }
  {
    Section s = top.sub({"map", "", "the obstacle map: its file and hash, the point/voxel capacities (§4.4.3)"});
    out.map_file = read_map_file_keys(s);  // file, hash (does not finish)
    out.map = read_map(s);                 // capacities; finishes the table
  }
  {
    Section s = top.sub({"restricted", "", "restricted surfaces: the blast stream's field and the blast-valve interlock (issue 20)"});
    out.restricted = read_restricted(s);
    out.vf2.params.stream = out.restricted.stream;  // the controller reads it from its VF² parameters
  }
  {
    Section s = top.sub({"coverage", "", "blasting coverage of the blast surface: the jet's footprint, the target dwell (issue 20)"});
    out.coverage = read_coverage(s);
    // The coarse cells are sized for the longest stream the model allows (J7's maximum, Table 3.1).
    const double j7_max = out.robot.joints[static_cast<std::size_t>(kJoints - 1)].max;
    if (j7_max > 0.0 && j7_max <= 5.0) out.coverage.max_stream_length = j7_max;
  }
  {
    Section s = top.sub({"haptic", "", "haptic force generation and limits (chapter 4, (4.1)-(4.15))"});
    out.haptic = read_haptic(s, out.vf2.params.attractive);  // (4.7) = (3.28) with [vf2]'s gains
  }
  {
    Section s = top.sub({"workspace", "", "haptic workspace scaling and drift (§4.3)"});
    out.workspace = read_workspace(s);
  }
  {
    Section s = top.sub({"hfsc", "", "haptic force speed control (§4.2)"});
    out.hfsc = read_hfsc(s);
  }
  {
    Section s = top.sub({"operator_model", "", "the simulated operator of the sim board and the HIL scenarios"});
    out.operator_model = read_operator_model(s);
  }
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
  {
    Section s = top.sub({"safety", "", "the safety supervisor: category-1 stop timeout, overrun budget"});
    out.safety = read_safety(s);
  }
  {
    Section s = top.sub({"board", "", "which board runs this configuration"});
    out.board = read_board(s);
  }
  {
    Section s = top.sub({"telemetry", "", "the runtime's telemetry ring and CSV log"});
    out.telemetry = read_telemetry(s);
  }
  {
    Section s = top.sub({"viewer", "", "the operator station: the page and the Foxglove WebSocket protocol (tools/viewer)"});
    out.viewer = read_viewer(s);
  }
  top.finish();
}

}  // namespace

void load_config_table(const toml::table& root, const std::string& file, LoadResult& r, ValueSink* values) {
  read_sections(&root, file, r.diagnostics, nullptr, values, r.config);
  // The cross-section rules judge values the readers accepted; on reader errors they would judge
  // defaults that stand in for the bad values, so they run only on a clean read.
  if (r.diagnostics.ok()) validate_config(r.config, &root, file, r.diagnostics);
}

LoadResult load_config(std::string_view text, const std::string& file, ValueSink* values) {
  LoadResult r;
  auto table = parse_toml(text, file, r.diagnostics);
  if (!table) return r;
  load_config_table(*table, file, r, values);
  return r;
}

SchemaSink config_schema() {
  SchemaSink sink;
  Diagnostics scratch;
  Config c;
  read_sections(nullptr, "<schema>", scratch, &sink, nullptr, c);
  return sink;
}

namespace {
// A Markdown table cell: `|` would end the cell (also inside backticks, in GitHub's tables), so it is escaped
// as `\|`, which renders as a pipe; a line break would end the row, so it becomes a space.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}
}  // namespace

std::string schema_markdown(const SchemaSink& schema) {
  std::string out = "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : schema.keys) {
    if (k.type == "table") continue;
    // Built with append: `"`" + std::string&&` draws g++ 12's false -Wrestrict at -O3 (GCC PR 105329).
    std::string def("`");
    if (k.default_value.empty()) def = "required";
    else def.append(cell(k.default_value)).append("`");
    out.append("| `").append(cell(k.path)).append("` | ").append(cell(k.type)).append(" | ").append(cell(k.unit));
    out.append(" | ").append(def).append(" | ").append(cell(k.allowed)).append(" | ").append(cell(k.doc)).append(" |\n");
  }
  return out;
}

}  // namespace vf2::config
