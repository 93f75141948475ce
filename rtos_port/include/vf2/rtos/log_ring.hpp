#pragma once
// Real-time-safe logging. The RT side writes a fixed-size LogRecord (timestamp, level, a pointer to a
// static format string, up to four numeric arguments) into an SPSC ring: no formatting, no
// allocation, no lock, no system call. A non-RT LogDrainer thread pops the records, formats them and
// writes them out. A full ring drops the record and counts it; the drainer reports every increase of
// the dropped count as its own line, so a loss is never silent.
//
// Format strings use `{}` placeholders, filled in order (integers in decimal, floating point with
// %.9g). The pointer is stored, not the text: pass string literals (static storage) only.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "vf2/hal/clock.hpp"
#include "vf2/rtos/spsc_ring.hpp"

namespace vf2::rtos {

using vf2::hal::Nanoseconds;

enum class LogLevel : std::uint8_t { kDebug, kInfo, kWarn, kError };
[[nodiscard]] const char* to_string(LogLevel level) noexcept;

struct LogArg {
  enum class Kind : std::uint8_t { kNone, kSigned, kUnsigned, kFloat };
  Kind kind = Kind::kNone;
  union {
    std::int64_t i;
    std::uint64_t u;
    double d;
  };
  LogArg() : u(0) {}
};

inline constexpr std::size_t kMaxLogArgs = 4;

struct LogRecord {
  Nanoseconds time = 0;
  const char* format = nullptr;  // static storage
  LogLevel level = LogLevel::kInfo;
  std::uint8_t arg_count = 0;
  std::array<LogArg, kMaxLogArgs> args{};
};

// Formats one record as "[   12.345678901] WARN  <source>: text" (non-RT side only).
[[nodiscard]] std::string format_log_record(const LogRecord& record, const char* source);
// Substitutes the arguments into the format (exposed for tests).
[[nodiscard]] std::string format_log_message(const LogRecord& record);

// One producer (one RT thread) per LogRing; the drainer may serve several rings.
class LogRing {
 public:
  LogRing(std::size_t capacity, std::string source);
  LogRing(const LogRing&) = delete;
  LogRing& operator=(const LogRing&) = delete;

  // Producer. Returns false (and counts a drop) when the ring is full.
  template <std::size_t N, typename... Args>
  bool log(Nanoseconds now, LogLevel level, const char (&format)[N], Args... args) noexcept {
    static_assert(sizeof...(Args) <= kMaxLogArgs, "LogRing::log: at most 4 arguments");
    static_assert((std::is_arithmetic_v<Args> && ...), "LogRing::log: arguments must be numbers");
    LogRecord record;
    record.time = now;
    record.format = format;
    record.level = level;
    record.arg_count = static_cast<std::uint8_t>(sizeof...(Args));
    std::size_t i = 0;
    ((record.args[i++] = pack(args)), ...);
    return push(record);
  }
  bool push(const LogRecord& record) noexcept;

  // Consumer (the drainer).
  bool try_pop(LogRecord& out) noexcept { return ring_.try_pop(out); }

  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return ring_.capacity(); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t pushed() const noexcept { return pushed_.load(std::memory_order_relaxed); }

 private:
  template <typename A>
  static LogArg pack(A value) noexcept {
    LogArg arg;
    if constexpr (std::is_floating_point_v<A>) {
      arg.kind = LogArg::Kind::kFloat;
      arg.d = static_cast<double>(value);
    } else if constexpr (std::is_signed_v<A>) {
      arg.kind = LogArg::Kind::kSigned;
      arg.i = static_cast<std::int64_t>(value);
    } else {
      arg.kind = LogArg::Kind::kUnsigned;
      arg.u = static_cast<std::uint64_t>(value);
    }
    return arg;
  }

  SpscRing<LogRecord> ring_;
  std::string source_;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> pushed_{0};
};

// Drains LogRings on a non-RT thread (or synchronously with drain_once()) and writes formatted lines
// to a sink (default: stderr).
class LogDrainer {
 public:
  using Sink = std::function<void(const std::string& line)>;
  explicit LogDrainer(Sink sink = {}, Nanoseconds poll_period = 10 * vf2::hal::kNsPerMs);
  ~LogDrainer();
  LogDrainer(const LogDrainer&) = delete;
  LogDrainer& operator=(const LogDrainer&) = delete;

  // Before start() only.
  void add(LogRing& ring);
  void start();
  // Stops the thread and drains what is left. Idempotent.
  void stop();
  // Pops and writes everything available now, reports new drops; returns the number of lines written
  // (records + drop reports). Not concurrently with a running drainer thread.
  std::size_t drain_once();

  [[nodiscard]] std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t dropped_reported() const noexcept {
    return dropped_reported_.load(std::memory_order_relaxed);
  }

 private:
  struct Source {
    LogRing* ring;
    std::uint64_t dropped_seen;
  };
  Sink sink_;
  Nanoseconds poll_period_;
  std::vector<Source> sources_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> dropped_reported_{0};
};

}  // namespace vf2::rtos
