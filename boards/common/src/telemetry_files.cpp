#include "vf2/board/telemetry_files.hpp"

#include <cstdio>
#include <stdexcept>

namespace vf2::board {

namespace {
constexpr std::string_view kIndexMagic = "vf2-telemetry-index 1\n";

std::string segment_name(std::uint64_t n) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "telemetry-%06llu.csv", static_cast<unsigned long long>(n));
  return buf;
}
}  // namespace

std::vector<RotatingTelemetryFiles::Segment> RotatingTelemetryFiles::parse_index(std::string_view t, std::uint64_t& next,
                                                                                std::string& error) {
  std::vector<Segment> out;
  next = 0;
  if (t.substr(0, kIndexMagic.size()) != kIndexMagic) {
    error = "not a telemetry index (expected \"vf2-telemetry-index 1\")";
    return {};
  }
  std::size_t at = kIndexMagic.size();
  bool have_next = false;
  while (at < t.size()) {
    const std::size_t nl = t.find('\n', at);
    if (nl == std::string_view::npos) {
      error = "truncated line at byte " + std::to_string(at);
      return {};
    }
    const std::string line(t.substr(at, nl - at));
    at = nl + 1;
    unsigned long long a = 0;
    char name[64];
    if (!have_next) {
      if (std::sscanf(line.c_str(), "next: %llu", &a) != 1) {
        error = "expected \"next: N\", got \"" + line + "\"";
        return {};
      }
      next = a;
      have_next = true;
      continue;
    }
    if (std::sscanf(line.c_str(), "%63s %llu", name, &a) != 2) {
      error = "expected \"<segment> <bytes>\", got \"" + line + "\"";
      return {};
    }
    out.push_back(Segment{name, a});
  }
  if (!have_next) error = "no \"next:\" line";
  return error.empty() ? out : std::vector<Segment>{};
}

RotatingTelemetryFiles::RotatingTelemetryFiles(FileSystem& fs, std::string dir, TelemetryFilesLimits limits)
    : fs_(fs), dir_(std::move(dir)), limits_(limits) {
  if (limits_.segment_bytes == 0 || limits_.total_bytes < limits_.segment_bytes)
    throw std::invalid_argument("telemetry files: the total size (" + std::to_string(limits_.total_bytes) +
                                " bytes) must hold at least one segment (" + std::to_string(limits_.segment_bytes) + " bytes)");
  fs_.make_dirs(dir_);
  if (const auto text = fs_.read(index_path())) {
    std::string why;
    segments_ = parse_index(*text, next_, why);
    if (!why.empty()) {
      // An index is only ever replaced atomically, so this is damage from outside: start a new series
      // after the highest number we can be sure of (none), and say so.
      error_ = index_path() + ": " + why + "; starting a new index (older segments are no longer rotated)";
      segments_.clear();
      next_ = 0;
    }
  }
  // Adopt the segment the last run reserved but did not index (a cut between writing it and the index).
  std::uint64_t last = 0;
  for (const Segment& s : segments_) {
    unsigned long long n = 0;
    if (std::sscanf(s.name.c_str(), "telemetry-%llu.csv", &n) == 1 && n + 1 > last) last = n + 1;
  }
  for (std::uint64_t n = last; n < next_; ++n) {
    fs_.remove(segment_path(segment_name(n)) + ".tmp");
    if (const auto content = fs_.read(segment_path(segment_name(n)))) segments_.push_back(Segment{segment_name(n), content->size()});
  }
  buffer_.reserve(static_cast<std::size_t>(limits_.segment_bytes) + 4096);
}

std::uint64_t RotatingTelemetryFiles::total_bytes() const {
  std::uint64_t t = 0;
  for (const Segment& s : segments_) t += s.bytes;
  return t;
}

void RotatingTelemetryFiles::write_index() {
  std::string text(kIndexMagic);
  text += "next: " + std::to_string(next_) + "\n";
  for (const Segment& s : segments_) text += s.name + " " + std::to_string(s.bytes) + "\n";
  write_file_atomically(fs_, index_path(), text);
}

void RotatingTelemetryFiles::begin(std::string_view header) { header_ = std::string(header); }

bool RotatingTelemetryFiles::write_row(std::string_view row) {
  buffer_ += row;
  ++buffered_rows_;
  if (buffer_.size() < limits_.segment_bytes) return true;
  return commit({});
}

bool RotatingTelemetryFiles::end(std::string_view footer) { return commit(footer); }

bool RotatingTelemetryFiles::commit(std::string_view tail) {
  if (buffer_.empty() && tail.empty()) return true;
  try {
    const std::string name = segment_name(next_);
    ++next_;
    write_index();  // reserve the number first (see the header)
    std::string content = header_;
    content += buffer_;
    content += tail;
    write_file_atomically(fs_, segment_path(name), content);
    segments_.push_back(Segment{name, content.size()});
    buffer_.clear();
    buffered_rows_ = 0;
    write_index();
    // Oldest first, until the rest fits; the newest segment always stays.
    std::size_t drop = 0;
    std::uint64_t total = total_bytes();
    while (segments_.size() - drop > 1 && total > limits_.total_bytes) total -= segments_[drop++].bytes;
    if (drop > 0) {
      for (std::size_t i = 0; i < drop; ++i) fs_.remove(segment_path(segments_[i].name));
      segments_.erase(segments_.begin(), segments_.begin() + static_cast<std::ptrdiff_t>(drop));
      write_index();
    }
    return true;
  } catch (const FileSystemError& e) {
    error_ = e.what();
    if (buffered_rows_ > 1) lost_rows_ += buffered_rows_ - 1;
    buffered_rows_ = 0;
    buffer_.clear();  // these rows are lost (counted by the recorder); the next segment tries again
    return false;
  }
}

}  // namespace vf2::board
