#pragma once
// The view's channels, shared by the live server (Foxglove WebSocket protocol v1) and the MCAP recorder,
// so a recording opens in Foxglove/Lichtblick with the same layout as the live view. JSON encoding with
// jsonschema schemas; the foxglove.* schemas where one fits. Non-real-time (allocates strings).
#include <cstdint>
#include <string>
#include <vector>

#include "vf2/runtime/view_snapshot.hpp"

namespace vf2::viewer {

enum class Topic : std::uint8_t { Transforms, Scene, Map, State, Timing, Haptic, Log, Coverage };
inline constexpr int kTopicCount = 8;

struct ChannelInfo {
  Topic topic;
  std::string name;         // e.g. "/vf2/scene"
  std::string schema_name;  // e.g. "foxglove.SceneUpdate"
  std::string schema;       // the JSON Schema text (jsonschema encoding)
};

// Every channel, in Topic order.
[[nodiscard]] const std::vector<ChannelInfo>& channels();

// One message of a snapshot on a channel (JSON text). Map and Log have their own functions.
[[nodiscard]] std::string render(Topic topic, const runtime::ViewSnapshot& s);
// foxglove.PointCloud of the map (x, y, z float32, base64 in JSON).
[[nodiscard]] std::string render_map(const runtime::ViewMap& map, std::int64_t time_ns);
// foxglove.PointCloud of the coverage voxels coloured by their status and the restricted points in their
// own colour (x, y, z float32; red, green, blue, alpha uint8: Foxglove's "RGBA (separate fields)" mode).
[[nodiscard]] std::string render_coverage(const runtime::ViewCoverage& coverage, std::int64_t time_ns);
// The colour of a coverage status (CoverageStatus as a byte) and of a restricted point, r g b a in 0..255.
inline constexpr std::array<std::uint8_t, 4> kRestrictedColour{30, 90, 255, 255};  // blue: the stream must never hit it
[[nodiscard]] std::array<std::uint8_t, 4> coverage_colour(std::uint8_t status);
// foxglove.Log: level 1 debug … 5 fatal.
[[nodiscard]] std::string render_log(std::int64_t time_ns, int level, const std::string& message);

// Log lines derived from consecutive snapshots: supervisor transitions (with the reason), e-stop
// pressed/released, map swaps. next() returns the lines the step from the previous snapshot produced.
class LogFromSnapshots {
 public:
  struct Line {
    int level;
    std::string message;
  };
  std::vector<Line> next(const runtime::ViewSnapshot& s);

 private:
  bool have_ = false;
  runtime::ViewSnapshot prev_{};
};

// "Teleop", "E-stop latched", … and the reason text, as the page and the log say them.
[[nodiscard]] std::string state_text(std::uint8_t state);
[[nodiscard]] std::string reason_text(std::uint8_t reason);

// Colour of a capsule by its clearance (r, g, b in 0..1): red at or inside D_min, yellow at 0.1 m, green
// from 0.3 m; grey when no obstacle is in range.
[[nodiscard]] std::array<double, 3> clearance_colour(bool found, double clearance_m);

// Standard base64 (RFC 4648, with padding): the PointCloud channel's data and the WebSocket accept key.
[[nodiscard]] std::string base64(const std::uint8_t* p, std::size_t n);

}  // namespace vf2::viewer
