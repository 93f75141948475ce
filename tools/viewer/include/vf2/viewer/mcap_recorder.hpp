#pragma once
// The view's channels into an MCAP file: drains the ViewPublisher's record ring (snapshots every
// record_period of the tick clock) on its own non-real-time thread, writes every channel of channels()
// per snapshot, the map on every new generation, and log lines for state changes. CSV stays for plots.
#include <atomic>
#include <string>
#include <thread>

#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/viewer/channels.hpp"
#include "vf2/viewer/mcap_writer.hpp"

namespace vf2::viewer {

struct McapRecordSummary {
  std::string path;
  std::uint64_t snapshots = 0;  // snapshots written
  std::uint64_t messages = 0;   // MCAP messages (all channels)
  std::uint64_t dropped = 0;    // snapshots the full ring refused (never written)
  std::string error;            // "" = the file is complete
};

class McapRecorder {
 public:
  explicit McapRecorder(runtime::ViewPublisher& view) : view_(view) {}
  ~McapRecorder();
  // Creates the file with every schema and channel. false with `error` naming the path and the reason.
  bool open(const std::string& path, std::string& error, const McapOptions& options = {});
  // A thread that drains the ring every 20 ms (the sim's --realtime and the bridge PC), pinned to `cpu`
  // unless it is -1 (keep it off the control thread's CPU, like the server's).
  void start(int cpu = -1);
  // Synchronous: writes every pending snapshot now (not while the thread runs). Returns how many.
  std::size_t drain();
  // Stops the thread, writes what is left, closes the file (summary, footer). Idempotent.
  McapRecordSummary finish();

 private:
  void write_snapshot(const runtime::ViewSnapshot& s);
  runtime::ViewPublisher& view_;
  McapWriter writer_;
  std::uint16_t channel_[kTopicCount]{};
  LogFromSnapshots log_;
  std::uint64_t map_generation_written_ = 0;
  // /vf2/coverage: the per-voxel picture, written on the first snapshot, then when it changed at most once a
  // second of the tick clock, and once more at the end of the recording; stamped with the newest published
  // snapshot's time at the read (mcap_recorder.cpp).
  bool coverage_written_ = false;
  std::uint64_t coverage_changes_written_ = 0;
  std::int64_t coverage_written_ns_ = 0, last_time_ns_ = 0;
  void write_coverage(std::int64_t time_ns);
  std::thread thread_;
  std::atomic<bool> stop_{false};
  bool finished_ = false;
  McapRecordSummary summary_;
};

}  // namespace vf2::viewer
