#include "vf2/viewer/channels.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vf2/core/supervisor.hpp"
#include "vf2/hal/haptic_device.hpp"
#include "vf2/hal/robot_link.hpp"
#include "vf2/runtime/teleop_targets.hpp"

namespace vf2::viewer {

using nlohmann::ordered_json;

namespace {

// --- JSON Schemas (draft 2020-12 subset, as Foxglove's own foxglove.* jsonschemas) -----------------
ordered_json num() { return {{"type", "number"}}; }
ordered_json integer() { return {{"type", "integer"}}; }
ordered_json text() { return {{"type", "string"}}; }
ordered_json boolean() { return {{"type", "boolean"}}; }
ordered_json object(const ordered_json& props) {
  ordered_json o{{"type", "object"}, {"properties", props}};
  return o;
}
ordered_json array_of(const ordered_json& items) { return {{"type", "array"}, {"items", items}}; }
ordered_json time_schema() { return object({{"sec", integer()}, {"nsec", integer()}}); }
ordered_json vec3_schema() { return object({{"x", num()}, {"y", num()}, {"z", num()}}); }
ordered_json quat_schema() { return object({{"x", num()}, {"y", num()}, {"z", num()}, {"w", num()}}); }
ordered_json pose_schema() { return object({{"position", vec3_schema()}, {"orientation", quat_schema()}}); }
ordered_json color_schema() { return object({{"r", num()}, {"g", num()}, {"b", num()}, {"a", num()}}); }
std::string titled(const char* title, ordered_json o) {
  ordered_json s{{"$schema", "https://json-schema.org/draft/2020-12/schema"}, {"title", title}};
  for (auto& [k, v] : o.items()) s[k] = v;
  return s.dump();
}

std::string frame_transforms_schema() {
  const ordered_json tf = object({{"timestamp", time_schema()},
                                  {"parent_frame_id", text()},
                                  {"child_frame_id", text()},
                                  {"translation", vec3_schema()},
                                  {"rotation", quat_schema()}});
  return titled("foxglove.FrameTransforms", object({{"transforms", array_of(tf)}}));
}

std::string scene_update_schema() {
  const ordered_json arrow = object({{"pose", pose_schema()},
                                     {"shaft_length", num()},
                                     {"shaft_diameter", num()},
                                     {"head_length", num()},
                                     {"head_diameter", num()},
                                     {"color", color_schema()}});
  const ordered_json cube = object({{"pose", pose_schema()}, {"size", vec3_schema()}, {"color", color_schema()}});
  const ordered_json sphere = cube;
  const ordered_json cylinder = object({{"pose", pose_schema()},
                                        {"size", vec3_schema()},
                                        {"bottom_scale", num()},
                                        {"top_scale", num()},
                                        {"color", color_schema()}});
  const ordered_json line = object({{"type", integer()},
                                    {"pose", pose_schema()},
                                    {"thickness", num()},
                                    {"scale_invariant", boolean()},
                                    {"points", array_of(vec3_schema())},
                                    {"color", color_schema()},
                                    {"colors", array_of(color_schema())},
                                    {"indices", array_of(integer())}});
  const ordered_json textp = object({{"pose", pose_schema()},
                                     {"billboard", boolean()},
                                     {"font_size", num()},
                                     {"scale_invariant", boolean()},
                                     {"color", color_schema()},
                                     {"text", text()}});
  const ordered_json kv = object({{"key", text()}, {"value", text()}});
  const ordered_json entity = object({{"timestamp", time_schema()},
                                      {"frame_id", text()},
                                      {"id", text()},
                                      {"lifetime", time_schema()},
                                      {"frame_locked", boolean()},
                                      {"metadata", array_of(kv)},
                                      {"arrows", array_of(arrow)},
                                      {"cubes", array_of(cube)},
                                      {"spheres", array_of(sphere)},
                                      {"cylinders", array_of(cylinder)},
                                      {"lines", array_of(line)},
                                      {"triangles", array_of(object({}))},
                                      {"texts", array_of(textp)},
                                      {"models", array_of(object({}))}});
  const ordered_json deletion = object({{"timestamp", time_schema()}, {"type", integer()}, {"id", text()}});
  return titled("foxglove.SceneUpdate", object({{"deletions", array_of(deletion)}, {"entities", array_of(entity)}}));
}

std::string point_cloud_schema() {
  const ordered_json field = object({{"name", text()}, {"offset", integer()}, {"type", integer()}});
  return titled("foxglove.PointCloud", object({{"timestamp", time_schema()},
                                               {"frame_id", text()},
                                               {"pose", pose_schema()},
                                               {"point_stride", integer()},
                                               {"fields", array_of(field)},
                                               {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}}));
}

std::string log_schema() {
  return titled("foxglove.Log", object({{"timestamp", time_schema()},
                                        {"level", integer()},
                                        {"message", text()},
                                        {"name", text()},
                                        {"file", text()},
                                        {"line", integer()}}));
}

std::string state_schema() {
  return titled("vf2.State", object({{"time_ns", integer()},
                                     {"state", text()},
                                     {"reason", text()},
                                     {"estop", object({{"chain_ok", boolean()}, {"events", integer()}})},
                                     {"heartbeat_ok", boolean()},
                                     {"falcon", object({{"state", text()}, {"ok", boolean()}, {"enable_held", boolean()}})},
                                     {"robot_link", object({{"health", text()}, {"ok", boolean()}, {"error", integer()},
                                                            {"commands", integer()}})},
                                     {"drive_enable", boolean()},
                                     {"blast_valve", boolean()},
                                     {"clearance_m", array_of(object({{"name", text()}, {"found", boolean()},
                                                                      {"clearance", {{"type", {"number", "null"}}}}}))},
                                     {"intrusion_ticks", integer()},
                                     {"blast_interlock", object({{"holding", boolean()},
                                                                 {"restricted_distance_m", {{"type", {"number", "null"}}}},
                                                                 {"trips", integer()}})},
                                     {"coverage", object({{"fraction", {{"type", {"number", "null"}}}},
                                                          {"voxels", integer()},
                                                          {"blasted", integer()},
                                                          {"over_blasted", integer()},
                                                          {"status_changes", integer()}})},
                                     {"teleop", object({{"mode", {{"type", {"string", "null"}}}},
                                                        {"stream_length_m", {{"type", {"number", "null"}}}}})}}));
}

std::string timing_schema() {
  return titled("vf2.Timing", object({{"time_ns", integer()},
                                      {"tick", integer()},
                                      {"measured", boolean()},
                                      {"tick_p50_us", {{"type", {"number", "null"}}}},
                                      {"tick_p99_us", {{"type", {"number", "null"}}}},
                                      {"tick_max_us", {{"type", {"number", "null"}}}},
                                      {"overruns", integer()},
                                      {"overruns_in_window", integer()}}));
}

std::string haptic_schema() {
  return titled("vf2.HapticForce", object({{"time_ns", integer()},
                                           {"enabled", boolean()},
                                           {"force_device_n", vec3_schema()},
                                           {"norm_n", num()},
                                           {"force_attractive_n", vec3_schema()},
                                           {"force_repulsive_n", vec3_schema()},
                                           {"k_sc", num()}}));
}

// --- message helpers ----------------------------------------------------------------------------------
ordered_json stamp(std::int64_t ns) {
  const std::int64_t t = ns < 0 ? 0 : ns;
  return {{"sec", t / 1'000'000'000}, {"nsec", t % 1'000'000'000}};
}
ordered_json vec(const std::array<double, 3>& v) { return {{"x", v[0]}, {"y", v[1]}, {"z", v[2]}}; }
ordered_json vec(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
ordered_json quat(double x, double y, double z, double w) { return {{"x", x}, {"y", y}, {"z", z}, {"w", w}}; }
ordered_json identity_quat() { return quat(0, 0, 0, 1); }
ordered_json colour(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
ordered_json pose(const std::array<double, 3>& p, const ordered_json& q) { return {{"position", vec(p)}, {"orientation", q}}; }

// The rotation taking `from` (unit) onto `to` (unit), as a quaternion: the shortest arc.
ordered_json rotation_between(const std::array<double, 3>& from, const std::array<double, 3>& to_raw) {
  const double n = std::sqrt(to_raw[0] * to_raw[0] + to_raw[1] * to_raw[1] + to_raw[2] * to_raw[2]);
  if (!(n > 1e-12)) return identity_quat();
  const std::array<double, 3> to{to_raw[0] / n, to_raw[1] / n, to_raw[2] / n};
  const double d = from[0] * to[0] + from[1] * to[1] + from[2] * to[2];
  std::array<double, 3> c{from[1] * to[2] - from[2] * to[1], from[2] * to[0] - from[0] * to[2], from[0] * to[1] - from[1] * to[0]};
  if (d < -0.999999) {  // opposite: half a turn about any axis normal to `from`
    c = std::fabs(from[0]) < 0.9 ? std::array<double, 3>{0, -from[2], from[1]} : std::array<double, 3>{from[2], 0, -from[0]};
    const double cn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    return quat(c[0] / cn, c[1] / cn, c[2] / cn, 0);
  }
  const double w = 1.0 + d;
  const double qn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + w * w);
  return quat(c[0] / qn, c[1] / qn, c[2] / qn, w / qn);
}

ordered_json entity(const std::string& id, std::int64_t ns) {
  return {{"timestamp", stamp(ns)},   {"frame_id", "world"},           {"id", id},
          {"lifetime", stamp(0)},     {"frame_locked", false},         {"metadata", ordered_json::array()},
          {"arrows", ordered_json::array()}, {"cubes", ordered_json::array()}, {"spheres", ordered_json::array()},
          {"cylinders", ordered_json::array()}, {"lines", ordered_json::array()}, {"triangles", ordered_json::array()},
          {"texts", ordered_json::array()}, {"models", ordered_json::array()}};
}

// An arrow of force f (N) at p, 0.01 m per N, at most 0.5 m; none below 1 mN.
void add_arrow(ordered_json& e, const std::array<double, 3>& p, const std::array<double, 3>& f, const ordered_json& c) {
  const double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  if (!(n > 1e-3)) return;
  const double len = std::min(0.5, 0.01 * n);
  e["arrows"].push_back({{"pose", pose(p, rotation_between({1, 0, 0}, f))},
                         {"shaft_length", 0.75 * len},
                         {"shaft_diameter", 0.01},
                         {"head_length", 0.25 * len},
                         {"head_diameter", 0.025},
                         {"color", c}});
}

std::string name_of(const runtime::ViewCapsule& c, int i) {
  const std::size_t n = strnlen(c.name.data(), c.name.size());
  return n > 0 ? std::string(c.name.data(), n) : "capsule " + std::to_string(i + 1);
}

std::string render_scene(const runtime::ViewSnapshot& s) {
  ordered_json entities = ordered_json::array();
  // The link capsules, coloured by clearance; the nearest point of each with a line to it; its force.
  for (int i = 0; i < s.capsule_count; ++i) {
    const runtime::ViewCapsule& c = s.capsules[static_cast<std::size_t>(i)];
    ordered_json e = entity("capsule/" + std::to_string(i + 1), s.time_ns);
    e["metadata"].push_back({{"key", "name"}, {"value", name_of(c, i)}});
    const auto rgb = clearance_colour(c.found, c.clearance);
    const ordered_json col = colour(rgb[0], rgb[1], rgb[2], 0.55);
    const std::array<double, 3> axis{c.b[0] - c.a[0], c.b[1] - c.a[1], c.b[2] - c.a[2]};
    const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const std::array<double, 3> mid{(c.a[0] + c.b[0]) / 2, (c.a[1] + c.b[1]) / 2, (c.a[2] + c.b[2]) / 2};
    const double d = 2 * c.radius;
    if (len > 1e-9)
      e["cylinders"].push_back({{"pose", pose(mid, rotation_between({0, 0, 1}, axis))},
                                {"size", vec(d, d, len)},
                                {"bottom_scale", 1.0},
                                {"top_scale", 1.0},
                                {"color", col}});
    e["spheres"].push_back({{"pose", pose(c.a, identity_quat())}, {"size", vec(d, d, d)}, {"color", col}});
    e["spheres"].push_back({{"pose", pose(c.b, identity_quat())}, {"size", vec(d, d, d)}, {"color", col}});
    if (c.found) {
      e["lines"].push_back({{"type", 2},
                            {"pose", pose({0, 0, 0}, identity_quat())},
                            {"thickness", 2.0},
                            {"scale_invariant", true},
                            {"points", {vec(c.link_point), vec(c.obstacle_point)}},
                            {"color", colour(rgb[0], rgb[1], rgb[2], 1.0)},
                            {"colors", ordered_json::array()},
                            {"indices", ordered_json::array()}});
      e["spheres"].push_back({{"pose", pose(c.obstacle_point, identity_quat())}, {"size", vec(0.03, 0.03, 0.03)},
                              {"color", colour(1, 0.2, 0.2, 1)}});
      add_arrow(e, c.link_point, c.force, colour(1.0, 0.4, 0.1, 1.0));  // repulsive (3.53)
    }
    entities.push_back(std::move(e));
  }
  // Cursor 0_p_a and target, the attractive force at the spot, the blast stream, the mapping box.
  ordered_json op = entity("operator", s.time_ns);
  op["spheres"].push_back({{"pose", pose(s.cursor_world, identity_quat())}, {"size", vec(0.04, 0.04, 0.04)},
                           {"color", colour(0.2, 0.6, 1.0, 0.9)}});
  op["spheres"].push_back({{"pose", pose(s.target, identity_quat())}, {"size", vec(0.03, 0.03, 0.03)},
                           {"color", colour(1.0, 1.0, 0.2, 0.9)}});
  add_arrow(op, s.ee_position, s.force_attractive, colour(0.2, 0.9, 0.3, 1.0));  // F_att (3.28)
  op["lines"].push_back({{"type", 0},
                         {"pose", pose({0, 0, 0}, identity_quat())},
                         {"thickness", s.blast_valve ? 6.0 : 2.0},
                         {"scale_invariant", true},
                         {"points", {vec(s.nozzle), vec(s.ee_position)}},
                         {"color", s.blast_valve ? colour(0.85, 0.75, 0.55, 1.0) : colour(0.6, 0.6, 0.6, 0.4)},
                         {"colors", ordered_json::array()},
                         {"indices", ordered_json::array()}});
  const ordered_json box_q = quat(s.mapping_rotation[0], s.mapping_rotation[1], s.mapping_rotation[2], s.mapping_rotation[3]);
  const double side = 2 * s.mapping_half_size;
  op["cubes"].push_back({{"pose", pose(s.mapping_origin, box_q)}, {"size", vec(side, side, side)},
                         {"color", colour(0.3, 0.5, 1.0, 0.08)}});
  entities.push_back(std::move(op));
  return ordered_json{{"deletions", ordered_json::array()}, {"entities", entities}}.dump();
}

std::string render_transforms(const runtime::ViewSnapshot& s) {
  ordered_json tfs = ordered_json::array();
  for (int k = 1; k <= s.frame_count; ++k) {
    const auto& f = s.frames[static_cast<std::size_t>(k)];
    tfs.push_back({{"timestamp", stamp(s.time_ns)},
                   {"parent_frame_id", "world"},
                   {"child_frame_id", "frame_" + std::to_string(k)},
                   {"translation", vec(f[0], f[1], f[2])},
                   {"rotation", quat(f[3], f[4], f[5], f[6])}});
  }
  return ordered_json{{"transforms", tfs}}.dump();
}

ordered_json maybe_us(bool known, std::int64_t ns) {
  return known ? ordered_json(static_cast<double>(ns) * 1e-3) : ordered_json(nullptr);  // nothing measured: null, not 0
}

// Teleop's interaction mode and the operator's stream length; null outside Teleop (no mode in force).
ordered_json teleop_state(const runtime::ViewSnapshot& s) {
  if (s.teleop_mode == 0) return {{"mode", nullptr}, {"stream_length_m", nullptr}};
  const auto mode = static_cast<runtime::TeleopMode>(s.teleop_mode - 1);
  return {{"mode", runtime::to_string(mode)}, {"stream_length_m", s.teleop_stream_length}};
}

std::string render_state(const runtime::ViewSnapshot& s) {
  ordered_json caps = ordered_json::array();
  for (int i = 0; i < s.capsule_count; ++i) {
    const auto& c = s.capsules[static_cast<std::size_t>(i)];
    caps.push_back({{"name", name_of(c, i)}, {"found", c.found}, {"clearance", c.found ? ordered_json(c.clearance) : ordered_json(nullptr)}});
  }
  return ordered_json{{"time_ns", s.time_ns},
                      {"state", state_text(s.state)},
                      {"reason", reason_text(s.reason)},
                      {"estop", {{"chain_ok", s.estop_ok}, {"events", s.estop_events}}},
                      {"heartbeat_ok", s.heartbeat_ok},
                      {"falcon", {{"state", hal::to_string(static_cast<hal::HapticState>(s.haptic_state))},
                                  {"ok", s.haptic_ok},
                                  {"enable_held", s.enable_held}}},
                      {"robot_link", {{"health", hal::to_string(static_cast<hal::LinkHealth>(s.robot_health))},
                                      {"ok", s.robot_link_ok},
                                      {"error", s.robot_error},
                                      {"commands", s.robot_commands}}},
                      {"drive_enable", s.drive_enable},
                      {"blast_valve", s.blast_valve},
                      {"clearance_m", caps},
                      {"intrusion_ticks", s.intrusion_ticks},
                      // The interlock's verdict and what it judged (null: not measured, never 0).
                      {"blast_interlock", {{"holding", s.valve_interlocked},
                                           {"restricted_distance_m", std::isfinite(s.restricted_distance) ? ordered_json(s.restricted_distance) : ordered_json(nullptr)},
                                           {"trips", s.interlock_trips}}},
                      {"coverage", {{"fraction", std::isfinite(s.coverage) ? ordered_json(s.coverage) : ordered_json(nullptr)},
                                    {"voxels", s.coverage_voxels},
                                    {"blasted", s.coverage_blasted},
                                    {"over_blasted", s.coverage_over},
                                    {"status_changes", s.coverage_changes}}},
                      {"teleop", teleop_state(s)}}
      .dump();
}

std::string render_timing(const runtime::ViewSnapshot& s) {
  return ordered_json{{"time_ns", s.time_ns},
                      {"tick", s.tick},
                      {"measured", s.timing_known},
                      {"tick_p50_us", maybe_us(s.timing_known, s.tick_p50_ns)},
                      {"tick_p99_us", maybe_us(s.timing_known, s.tick_p99_ns)},
                      {"tick_max_us", maybe_us(s.timing_known, s.tick_max_ns)},
                      {"overruns", s.runner_overruns},
                      {"overruns_in_window", s.overruns}}
      .dump();
}

std::string render_haptic(const runtime::ViewSnapshot& s) {
  return ordered_json{{"time_ns", s.time_ns},
                      {"enabled", s.haptic_force_on},
                      {"force_device_n", vec(s.force_haptic)},
                      {"norm_n", s.force_haptic_norm},
                      {"force_attractive_n", vec(s.force_attractive)},
                      {"force_repulsive_n", vec(s.force_repulsive)},
                      {"k_sc", s.k_sc}}
      .dump();
}

}  // namespace

std::string base64(const std::uint8_t* p, std::size_t n) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t v = (std::uint32_t{p[i]} << 16) | (i + 1 < n ? std::uint32_t{p[i + 1]} << 8 : 0) | (i + 2 < n ? p[i + 2] : 0);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < n ? kAlphabet[v & 63] : '=');
  }
  return out;
}

const std::vector<ChannelInfo>& channels() {
  static const std::vector<ChannelInfo> kChannels = {
      {Topic::Transforms, "/vf2/tf", "foxglove.FrameTransforms", frame_transforms_schema()},
      {Topic::Scene, "/vf2/scene", "foxglove.SceneUpdate", scene_update_schema()},
      {Topic::Map, "/vf2/map", "foxglove.PointCloud", point_cloud_schema()},
      {Topic::State, "/vf2/state", "vf2.State", state_schema()},
      {Topic::Timing, "/vf2/timing", "vf2.Timing", timing_schema()},
      {Topic::Haptic, "/vf2/haptic", "vf2.HapticForce", haptic_schema()},
      {Topic::Log, "/vf2/log", "foxglove.Log", log_schema()},
      {Topic::Coverage, "/vf2/coverage", "foxglove.PointCloud", point_cloud_schema()},
  };
  return kChannels;
}

std::string render(Topic topic, const runtime::ViewSnapshot& s) {
  switch (topic) {
    case Topic::Transforms: return render_transforms(s);
    case Topic::Scene: return render_scene(s);
    case Topic::State: return render_state(s);
    case Topic::Timing: return render_timing(s);
    case Topic::Haptic: return render_haptic(s);
    case Topic::Map:
    case Topic::Log:
    case Topic::Coverage: break;
  }
  return "{}";
}

std::string render_map(const runtime::ViewMap& map, std::int64_t time_ns) {
  std::vector<std::uint8_t> bytes(map.points.size() * 12);
  if (!bytes.empty()) std::memcpy(bytes.data(), map.points.data(), bytes.size());  // x86-64/aarch64: little-endian floats
  return ordered_json{{"timestamp", stamp(time_ns)},
                      {"frame_id", "world"},
                      {"pose", pose({0, 0, 0}, identity_quat())},
                      {"point_stride", 12},
                      {"fields", {{{"name", "x"}, {"offset", 0}, {"type", 7}},
                                  {{"name", "y"}, {"offset", 4}, {"type", 7}},
                                  {{"name", "z"}, {"offset", 8}, {"type", 7}}}},  // 7 = FLOAT32
                      {"data", base64(bytes.data(), bytes.size())}}
      .dump();
}

std::array<std::uint8_t, 4> coverage_colour(std::uint8_t status) {
  switch (static_cast<CoverageStatus>(status)) {
    case CoverageStatus::Untouched: return {220, 40, 40, 255};     // red: not blasted (the HIL plot's colour)
    case CoverageStatus::UnderTarget: return {255, 165, 0, 255};   // orange: blasted, under the target dwell
    case CoverageStatus::Blasted: return {40, 190, 60, 255};       // green: at the target
    case CoverageStatus::OverBlasted: return {170, 60, 210, 255};  // purple: over-blasted
  }
  return {128, 128, 128, 255};
}

std::string render_coverage(const runtime::ViewCoverage& c, std::int64_t time_ns) {
  // The restricted points first, then the voxels (the page and a test index them in that order).
  const std::size_t voxels = c.have_coverage ? c.centres.size() : 0;
  const std::size_t n = c.restricted.size() + voxels;
  std::vector<std::uint8_t> bytes(n * 16);
  auto put_point = [&](std::size_t i, const std::array<float, 3>& p, const std::array<std::uint8_t, 4>& rgba) {
    std::memcpy(&bytes[16 * i], p.data(), 12);  // x86-64/aarch64: little-endian floats
    std::memcpy(&bytes[16 * i + 12], rgba.data(), 4);
  };
  for (std::size_t i = 0; i < c.restricted.size(); ++i) put_point(i, c.restricted[i], kRestrictedColour);
  for (std::size_t i = 0; i < voxels; ++i) put_point(c.restricted.size() + i, c.centres[i], coverage_colour(c.status[i]));
  return ordered_json{{"timestamp", stamp(time_ns)},
                      {"frame_id", "world"},
                      {"pose", pose({0, 0, 0}, identity_quat())},
                      {"point_stride", 16},
                      {"fields", {{{"name", "x"}, {"offset", 0}, {"type", 7}},
                                  {{"name", "y"}, {"offset", 4}, {"type", 7}},
                                  {{"name", "z"}, {"offset", 8}, {"type", 7}},  // 7 = FLOAT32
                                  {{"name", "red"}, {"offset", 12}, {"type", 1}},
                                  {{"name", "green"}, {"offset", 13}, {"type", 1}},
                                  {{"name", "blue"}, {"offset", 14}, {"type", 1}},
                                  {{"name", "alpha"}, {"offset", 15}, {"type", 1}}}},  // 1 = UINT8
                      {"data", base64(bytes.data(), bytes.size())}}
      .dump();
}

std::string render_log(std::int64_t time_ns, int level, const std::string& message) {
  return ordered_json{{"timestamp", stamp(time_ns)}, {"level", level}, {"message", message}, {"name", "vf2d"}, {"file", ""}, {"line", 0}}
      .dump();
}

std::vector<LogFromSnapshots::Line> LogFromSnapshots::next(const runtime::ViewSnapshot& s) {
  std::vector<Line> out;
  if (!have_) {
    out.push_back({2, "supervisor: " + state_text(s.state) + " (" + reason_text(s.reason) + ")"});
  } else {
    if (s.state != prev_.state)
      out.push_back({s.state == static_cast<std::uint8_t>(SafetyState::EStopLatched) || s.state == static_cast<std::uint8_t>(SafetyState::Fault) ? 4 : 2,
                     "supervisor: " + state_text(prev_.state) + " -> " + state_text(s.state) + " (" + reason_text(s.reason) + ")"});
    if (s.estop_ok != prev_.estop_ok) out.push_back({s.estop_ok ? 2 : 4, s.estop_ok ? "e-stop chain healthy" : "e-stop pressed"});
    if (s.map_generation != prev_.map_generation) out.push_back({2, "map swapped (generation " + std::to_string(s.map_generation) + ")"});
  }
  prev_ = s;
  have_ = true;
  return out;
}

std::string state_text(std::uint8_t state) { return to_string(static_cast<SafetyState>(state)); }
std::string reason_text(std::uint8_t reason) { return to_string(static_cast<SafetyReason>(reason)); }

std::array<double, 3> clearance_colour(bool found, double clearance_m) {
  if (!found) return {0.55, 0.6, 0.55};
  const double t = std::clamp(clearance_m / 0.3, 0.0, 1.0);  // 0 at D_min, 1 at 0.3 m
  if (t < 1.0 / 3.0) return {1.0, 3.0 * t, 0.0};             // red → yellow (0.1 m)
  return {1.0 - (t - 1.0 / 3.0) * 1.5, 1.0, 0.0};            // yellow → green
}

}  // namespace vf2::viewer
