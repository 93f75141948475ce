#pragma once
// The site's telemetry on disk (#15 point 3): the CSV of every tick, cut into segments written whole
// under a directory, with a bounded total size (oldest segments deleted first) and an index.
//
//   DIR/index                     "vf2-telemetry-index 1", "next: N", then "<segment> <bytes>" oldest first
//   DIR/telemetry-000042.csv      the CSV header, then whole rows (the last segment also has the footer)
//
// Each segment is written with write_file_atomically (SEGMENT.tmp, fsync, rename, fsync of the directory),
// so after a power cut a segment is either absent or whole — never half a row. What a cut can lose is
// the rows still buffered in memory (at most one segment). The index is replaced atomically, too; it
// reserves the next segment's number before the segment is written, so a segment that became durable
// just before a cut (and is not yet indexed) is found and adopted at the next start instead of leaking.
// Deletion runs file first, index second: a cut in between leaves an index entry whose file is gone,
// which only over-counts the total (still bounded) until it is dropped at the next deletion.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vf2/board/file_system.hpp"
#include "vf2/rtos/telemetry.hpp"

namespace vf2::board {

struct TelemetryFilesLimits {
  std::uint64_t segment_bytes = 4u << 20;   // a segment is written once its rows reach this size
  std::uint64_t total_bytes = 2048ull << 20;  // segments beyond this (oldest first) are deleted
};

class RotatingTelemetryFiles final : public rtos::TelemetrySink {
 public:
  struct Segment {
    std::string name;
    std::uint64_t bytes = 0;
  };
  // Reads DIR/index (creating DIR), adopts a reserved segment a cut left unindexed. Throws
  // FileSystemError (or std::invalid_argument for limits with total < segment) naming the problem.
  RotatingTelemetryFiles(FileSystem& fs, std::string dir, TelemetryFilesLimits limits);

  void begin(std::string_view header) override;
  bool write_row(std::string_view row) override;
  bool end(std::string_view footer) override;

  [[nodiscard]] const std::vector<Segment>& segments() const { return segments_; }
  [[nodiscard]] std::uint64_t total_bytes() const;
  [[nodiscard]] std::string index_path() const { return dir_ + "/index"; }
  [[nodiscard]] std::string segment_path(const std::string& name) const { return dir_ + "/" + name; }
  [[nodiscard]] const std::string& last_error() const { return error_; }
  // Rows a failed segment write took with it (besides the one write_row reported).
  [[nodiscard]] std::uint64_t lost_rows() const { return lost_rows_; }

  // Parses an index file ("" on an unreadable one, with `error` set).
  static std::vector<Segment> parse_index(std::string_view text, std::uint64_t& next, std::string& error);

 private:
  bool commit(std::string_view tail);
  void write_index();

  FileSystem& fs_;
  std::string dir_;
  TelemetryFilesLimits limits_;
  std::vector<Segment> segments_;
  std::uint64_t next_ = 0;
  std::string header_;
  std::string buffer_;
  std::string error_;
  std::uint64_t buffered_rows_ = 0;
  std::uint64_t lost_rows_ = 0;
};

}  // namespace vf2::board
