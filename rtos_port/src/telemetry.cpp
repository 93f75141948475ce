#include "vf2/rtos/telemetry.hpp"

#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "vf2/rtos/monotonic_clock.hpp"

namespace vf2::rtos {

void hash_telemetry_record(Fnv1a64& hash, const TelemetryRecord& record) noexcept {
  for_each_telemetry_field(record, [&hash](std::string_view, const char*, const auto& value, TelemetryFieldKind kind) {
    if (kind == TelemetryFieldKind::kDeterministic) hash.update(&value, sizeof value);
  });
}

std::string telemetry_csv_header() {
  std::string header;
  TelemetryRecord dummy;
  for_each_telemetry_field(dummy, [&header](std::string_view name, const char* suffix, const auto&, TelemetryFieldKind) {
    if (!header.empty()) header += ',';
    header += name;
    header += suffix;
  });
  return header;
}

namespace {
template <typename V>
void append_value(std::string& out, V value) {
  char buf[40];
  if constexpr (std::is_floating_point_v<V>) {
    std::snprintf(buf, sizeof buf, "%.17g", value);
  } else if constexpr (std::is_signed_v<V>) {
    std::snprintf(buf, sizeof buf, "%" PRId64, static_cast<std::int64_t>(value));
  } else {
    std::snprintf(buf, sizeof buf, "%" PRIu64, static_cast<std::uint64_t>(value));
  }
  out += buf;
}
}  // namespace

std::string telemetry_csv_row(const TelemetryRecord& record) {
  std::string row;
  row.reserve(1024);
  bool first = true;
  for_each_telemetry_field(record, [&row, &first](std::string_view, const char*, const auto& value, TelemetryFieldKind) {
    if (!first) row += ',';
    first = false;
    append_value(row, value);
  });
  return row;
}

TelemetryRecorder::TelemetryRecorder(std::size_t ring_capacity) : ring_(ring_capacity) { line_.reserve(2048); }

TelemetryRecorder::~TelemetryRecorder() {
  if (file_ != nullptr || writer_.joinable()) finish();
}

void TelemetryRecorder::open(const std::string& path) {
  if (file_ != nullptr || finished_ || produced() > 0)
    throw std::logic_error("vf2::rtos::TelemetryRecorder::open: a recorder writes one file, opened before the first "
                           "record (already used for '" + path_ + "')");
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error("telemetry: cannot create CSV file '" + path + "': " + std::strerror(errno));
  path_ = path;
  const std::string header = telemetry_csv_header() + "\n";
  if (std::fputs(header.c_str(), file_) < 0)
    throw std::runtime_error("telemetry: cannot write the CSV header to '" + path + "': " + std::strerror(errno));
}

void TelemetryRecorder::open(TelemetrySink& sink) {
  if (file_ != nullptr || sink_ != nullptr || finished_ || produced() > 0)
    throw std::logic_error("vf2::rtos::TelemetryRecorder::open: a recorder writes one record, opened before the first "
                           "record");
  sink_ = &sink;
  path_ = "(sink)";
  sink.begin(telemetry_csv_header() + "\n");
}

bool TelemetryRecorder::record(const TelemetryRecord& record) noexcept {
  // The produced hash covers every tick, kept or not, so it depends only on what the loop computed.
  hash_telemetry_record(producer_hash_state_, record);
  produced_hash_.store(producer_hash_state_.value(), std::memory_order_relaxed);
  produced_.store(produced_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  if (ring_.try_push(record)) return true;
  const std::uint64_t dropped = dropped_.load(std::memory_order_relaxed);
  if (dropped == 0) first_dropped_tick_.store(record.tick, std::memory_order_relaxed);
  dropped_.store(dropped + 1, std::memory_order_relaxed);
  return false;
}

std::size_t TelemetryRecorder::write_pending() {
  std::size_t rows = 0;
  TelemetryRecord record;
  while (ring_.try_pop(record)) {
    line_ = telemetry_csv_row(record);
    line_ += '\n';
    const bool ok = sink_ != nullptr ? sink_->write_row(line_)
                                     : file_ != nullptr && std::fwrite(line_.data(), 1, line_.size(), file_) == line_.size();
    if (!ok) {
      ++write_errors_;
      continue;
    }
    hash_telemetry_record(written_hash_, record);
    written_.store(written_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    ++rows;
  }
  return rows;
}

void TelemetryRecorder::start_writer(Nanoseconds poll_period) {
  if (writer_.joinable()) return;
  if (poll_period <= 0) poll_period = vf2::hal::kNsPerMs;
  stop_.store(false, std::memory_order_relaxed);
  writer_ = std::thread([this, poll_period] {
    while (!stop_.load(std::memory_order_acquire)) {
      if (write_pending() == 0) sleep_until(monotonic_now() + poll_period);
    }
  });
}

std::size_t TelemetryRecorder::drain() {
  if (writer_.joinable()) throw std::logic_error("vf2::rtos::TelemetryRecorder::drain: the writer thread is running");
  return write_pending();
}

TelemetrySummary TelemetryRecorder::finish() {
  if (finished_) return final_;
  if (writer_.joinable()) {
    stop_.store(true, std::memory_order_release);
    writer_.join();
  }
  write_pending();
  TelemetrySummary s;
  s.path = path_;
  s.produced = produced();
  s.written = written();
  s.dropped = dropped();
  s.write_errors = write_errors_;
  s.first_dropped_tick = first_dropped_tick_.load(std::memory_order_relaxed);
  s.produced_hash = produced_hash();
  s.written_hash = written_hash_.value();
  if (sink_ != nullptr) {
    char footer[512];
    int n = std::snprintf(footer, sizeof footer,
                          "# telemetry summary: produced=%" PRIu64 " written=%" PRIu64 " dropped=%" PRIu64
                          " write_errors=%" PRIu64 "%s\n# fnv1a64: produced=0x%016" PRIx64 " written=0x%016" PRIx64 "\n",
                          s.produced, s.written, s.dropped, s.write_errors, s.complete() ? " (complete)" : " (INCOMPLETE)",
                          s.produced_hash, s.written_hash);
    if (n < 0) n = 0;
    if (!sink_->end(std::string_view(footer, static_cast<std::size_t>(n) < sizeof footer ? static_cast<std::size_t>(n) : sizeof footer - 1)))
      ++s.write_errors;
    sink_ = nullptr;
  }
  if (file_ != nullptr) {
    std::fprintf(file_,
                 "# telemetry summary: produced=%" PRIu64 " written=%" PRIu64 " dropped=%" PRIu64
                 " write_errors=%" PRIu64 "%s\n",
                 s.produced, s.written, s.dropped, s.write_errors, s.complete() ? " (complete)" : " (INCOMPLETE)");
    if (s.dropped > 0)
      std::fprintf(file_, "# first dropped record: tick %" PRIu64 " (the ring was full; the writer fell behind)\n",
                   s.first_dropped_tick);
    std::fprintf(file_, "# fnv1a64: produced=0x%016" PRIx64 " written=0x%016" PRIx64 "\n", s.produced_hash,
                 s.written_hash);
    if (std::fclose(file_) != 0) ++s.write_errors;
    file_ = nullptr;
  }
  final_ = s;
  finished_ = true;
  return s;
}

}  // namespace vf2::rtos
