#include "vf2/viewer/mcap_recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "vf2/viewer/view_server.hpp"

namespace vf2::viewer {

McapRecorder::~McapRecorder() { (void)finish(); }

bool McapRecorder::open(const std::string& path, std::string& error, const McapOptions& options) {
  if (!writer_.open(path, options, error)) return false;
  summary_.path = path;
  for (const ChannelInfo& c : channels()) {
    const std::uint16_t schema = writer_.add_schema(c.schema_name, "jsonschema", c.schema);
    channel_[static_cast<int>(c.topic)] = writer_.add_channel(schema, c.name, "json");
  }
  return true;
}

void McapRecorder::write_snapshot(const runtime::ViewSnapshot& s) {
  const auto t = static_cast<std::uint64_t>(s.time_ns < 0 ? 0 : s.time_ns);
  auto put = [&](Topic topic, const std::string& json) { (void)writer_.write(channel_[static_cast<int>(topic)], t, t, json); };
  if (s.map_generation != map_generation_written_) {
    const runtime::ViewMap map = view_.map();
    put(Topic::Map, render_map(map, s.time_ns));
    map_generation_written_ = s.map_generation;
  }
  for (Topic topic : {Topic::Transforms, Topic::Scene, Topic::State, Topic::Timing, Topic::Haptic}) put(topic, render(topic, s));
  for (const auto& line : log_.next(s)) put(Topic::Log, render_log(s.time_ns, line.level, line.message));
  if (!coverage_written_ || (s.coverage_changes != coverage_changes_written_ && s.time_ns >= coverage_written_ns_ + 1'000'000'000))
    write_coverage(s.time_ns);
  last_time_ns_ = s.time_ns;
  ++summary_.snapshots;
}

// The status bytes are read now, while the tick may run on: the picture is stamped with the newest snapshot the
// tick had published before the read (not with the drained snapshot, which the recorder can trail by up to
// half its ring: ~34 s of simulated time in lockstep). So a picture is never behind its stamp (classes only
// rise) and ahead of it only by the few µs the read takes; the per-tick figures in /vf2/state are exact.
void McapRecorder::write_coverage(std::int64_t time_ns) {
  runtime::ViewSnapshot newest;
  const std::int64_t stamp = view_.latest(newest) ? std::max(newest.time_ns, time_ns) : time_ns;
  const runtime::ViewCoverage cov = view_.coverage();
  const auto t = static_cast<std::uint64_t>(stamp < 0 ? 0 : stamp);
  (void)writer_.write(channel_[static_cast<int>(Topic::Coverage)], t, t, render_coverage(cov, stamp));
  coverage_written_ = true;
  coverage_changes_written_ = cov.changes;
  coverage_written_ns_ = stamp;
}

std::size_t McapRecorder::drain() {
  std::size_t n = 0;
  runtime::ViewSnapshot s;
  while (writer_.is_open() && view_.next_recorded(s)) {
    write_snapshot(s);
    ++n;
  }
  return n;
}

void McapRecorder::start(int cpu) {
  stop_.store(false);
  thread_ = std::thread([this, cpu] {
    std::string pin_error;
    if (!pin_current_thread(cpu, pin_error)) std::fprintf(stderr, "vf2 recorder: %s (the recorder runs unpinned)\n", pin_error.c_str());
    while (!stop_.load(std::memory_order_relaxed)) {
      (void)drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
}

McapRecordSummary McapRecorder::finish() {
  if (finished_ || !writer_.is_open()) return summary_;
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  (void)drain();
  if (summary_.snapshots > 0 && view_.coverage_changes() != coverage_changes_written_) write_coverage(last_time_ns_);  // the end's picture
  summary_.messages = writer_.stats().messages;
  summary_.dropped = view_.recorded_dropped();
  std::string error;
  if (!writer_.close(error)) summary_.error = error;
  finished_ = true;
  return summary_;
}

}  // namespace vf2::viewer
