#include "vf2/rtos/log_ring.hpp"

#include <cinttypes>
#include <stdexcept>

#include "vf2/rtos/monotonic_clock.hpp"

namespace vf2::rtos {

const char* to_string(LogLevel level) noexcept {
  switch (level) {
    case LogLevel::kDebug: return "DEBUG";
    case LogLevel::kInfo: return "INFO";
    case LogLevel::kWarn: return "WARN";
    case LogLevel::kError: return "ERROR";
  }
  return "?";
}

namespace {
std::string arg_text(const LogArg& arg) {
  char buf[40];
  switch (arg.kind) {
    case LogArg::Kind::kSigned: std::snprintf(buf, sizeof buf, "%" PRId64, arg.i); break;
    case LogArg::Kind::kUnsigned: std::snprintf(buf, sizeof buf, "%" PRIu64, arg.u); break;
    case LogArg::Kind::kFloat: std::snprintf(buf, sizeof buf, "%.9g", arg.d); break;
    case LogArg::Kind::kNone: return "{?}";
  }
  return buf;
}
}  // namespace

std::string format_log_message(const LogRecord& record) {
  std::string out;
  const char* f = record.format != nullptr ? record.format : "(null format)";
  std::size_t next_arg = 0;
  for (; *f != '\0'; ++f) {
    if (f[0] == '{' && f[1] == '}') {
      out += next_arg < record.arg_count ? arg_text(record.args[next_arg]) : std::string("{?}");
      ++next_arg;
      ++f;
    } else {
      out += *f;
    }
  }
  // Arguments without a placeholder are still shown: a log line never hides data.
  for (; next_arg < record.arg_count; ++next_arg) out += " " + arg_text(record.args[next_arg]);
  return out;
}

std::string format_log_record(const LogRecord& record, const char* source) {
  char stamp[48];
  const Nanoseconds t = record.time;
  const Nanoseconds sec = t / vf2::hal::kNsPerSec;
  const Nanoseconds frac = t % vf2::hal::kNsPerSec;
  std::snprintf(stamp, sizeof stamp, "[%6" PRId64 ".%09" PRId64 "] %-5s ", sec, frac < 0 ? -frac : frac,
                to_string(record.level));
  return std::string(stamp) + (source != nullptr ? source : "?") + ": " + format_log_message(record);
}

LogRing::LogRing(std::size_t capacity, std::string source) : ring_(capacity), source_(std::move(source)) {}

bool LogRing::push(const LogRecord& record) noexcept {
  if (!ring_.try_push(record)) {
    dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }
  pushed_.store(pushed_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  return true;
}

// ---------------------------------------------------------------------------------------------------
LogDrainer::LogDrainer(Sink sink, Nanoseconds poll_period)
    : sink_(sink ? std::move(sink) : Sink([](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); })),
      poll_period_(poll_period > 0 ? poll_period : vf2::hal::kNsPerMs) {}

LogDrainer::~LogDrainer() { stop(); }

void LogDrainer::add(LogRing& ring) {
  if (thread_.joinable()) throw std::logic_error("vf2::rtos::LogDrainer::add: drainer already running");
  sources_.push_back(Source{&ring, 0});
}

void LogDrainer::start() {
  if (thread_.joinable()) return;
  stop_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      drain_once();
      sleep_until(monotonic_now() + poll_period_);
    }
  });
}

void LogDrainer::stop() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  drain_once();
}

std::size_t LogDrainer::drain_once() {
  std::size_t lines = 0;
  LogRecord record;
  for (auto& src : sources_) {
    while (src.ring->try_pop(record)) {
      sink_(format_log_record(record, src.ring->source().c_str()));
      ++lines;
      written_.store(written_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
    // Read the drop count after draining: drops happened while the ring was full, i.e. before the
    // records just written were popped, so the report follows them.
    const std::uint64_t dropped = src.ring->dropped();
    if (dropped > src.dropped_seen) {
      const std::uint64_t fresh = dropped - src.dropped_seen;
      sink_("[log] " + src.ring->source() + ": " + std::to_string(fresh) + " record" + (fresh == 1 ? "" : "s") +
            " dropped (ring of " + std::to_string(src.ring->capacity()) + " records was full); " +
            std::to_string(dropped) + " dropped in total");
      src.dropped_seen = dropped;
      dropped_reported_.store(dropped_reported_.load(std::memory_order_relaxed) + fresh, std::memory_order_relaxed);
      ++lines;
    }
  }
  return lines;
}

}  // namespace vf2::rtos
