#include "vf2/config/path_file.hpp"

#include <charconv>
#include <cmath>

namespace vf2::config {

namespace {

// Splits on blanks; returns false when a field is not a finite number.
bool numbers(std::string_view line, std::vector<double>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + j, v);
    if (ec != std::errc() || ptr != line.data() + j || !std::isfinite(v)) return false;
    out.push_back(v);
    i = j;
  }
  return true;
}

std::string_view strip(std::string_view s) {
  const auto hash = s.find('#');
  if (hash != std::string_view::npos) s = s.substr(0, hash);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::optional<PathFile> parse_path_file(std::string_view text, const std::string& file, Diagnostics& diag) {
  PathFile out;
  const auto errors_before = diag.errors.size();
  auto error = [&](std::int64_t line, std::string value, std::string message) {
    diag.errors.push_back(Diagnostic{file, line, "", std::move(value), std::move(message)});
  };
  bool header = false;
  std::int64_t line_no = 0;
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::string_view line = strip(raw);
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    if (!header) {
      if (line != "vf2-path 1") {
        error(line_no, std::string(line), "expected the header 'vf2-path 1' (format and version) first");
        return std::nullopt;
      }
      header = true;
      continue;
    }
    if (line.rfind("speed_mm_s", 0) == 0) {
      if (!numbers(line.substr(10), v) || v.size() != 1 || !(v[0] > 0.0 && v[0] <= 1000.0)) {
        error(line_no, std::string(line), "speed_mm_s takes one number in (0, 1000] mm/s");
        continue;
      }
      out.speed = v[0] * kMmToM;
      continue;
    }
    if (!numbers(line, v) || v.size() != 7) {
      error(line_no, std::string(line), "expected 7 numbers: x_mm y_mm z_mm nx ny nz stream_mm");
      continue;
    }
    const Vec3 n(v[3], v[4], v[5]);
    if (n.norm() < 1e-9) {
      error(line_no, std::string(line), "the direction (nx, ny, nz) must not be zero");
      continue;
    }
    if (!(v[6] >= 100.0 && v[6] <= 500.0)) {
      error(line_no, std::string(line), "stream_mm must be within [100, 500] (the blast stream's effective range)");
      continue;
    }
    if (out.waypoints.size() == kMaxWaypoints) {
      error(line_no, "", "more than " + std::to_string(kMaxWaypoints) + " waypoints");
      return std::nullopt;
    }
    out.waypoints.push_back(Waypoint{Vec3(v[0], v[1], v[2]) * kMmToM, n.normalized(), v[6] * kMmToM});
  }
  if (!header) error(line_no, "", "empty path file: expected the header 'vf2-path 1'");
  else if (out.waypoints.size() < 2 && diag.errors.size() == errors_before)
    error(line_no, "", "a path needs at least 2 waypoints, found " + std::to_string(out.waypoints.size()));
  if (diag.errors.size() != errors_before) return std::nullopt;
  return out;
}

}  // namespace vf2::config
