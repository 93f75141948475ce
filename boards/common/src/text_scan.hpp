#pragma once
// Internal helpers of the importers: line splitting with positions, tokenising, strict numbers.
#include <charconv>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vf2/board/point_import.hpp"

namespace vf2::board::detail {

// The importers' two kinds of error: where in a text header (line) or a binary body (byte offset).
[[noreturn]] inline void throw_at_line(const std::string& source, std::size_t line, const std::string& what) {
  throw ImportError(source + ": line " + std::to_string(line) + ": " + what);
}
[[noreturn]] inline void throw_at_byte(const std::string& source, std::size_t at, const std::string& what) {
  throw ImportError(source + ": byte " + std::to_string(at) + ": " + what);
}

// Walks text line by line; remembers the 1-based line number and the byte offset after the line.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  // Next line without its "\n" (and without a trailing "\r"); nullopt at the end.
  std::optional<std::string_view> next() {
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t nl = text_.find('\n', pos_);
    const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
    std::string_view line = text_.substr(pos_, end - pos_);
    pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }
  [[nodiscard]] std::size_t line() const { return line_; }      // of the line last returned
  [[nodiscard]] std::size_t offset() const { return pos_; }     // first byte after it
  [[nodiscard]] bool ended_with_newline() const { return pos_ > 0 && text_[pos_ - 1] == '\n'; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// The splitters fill `out` (cleared first) so that a caller splitting millions of lines reuses one
// vector instead of allocating one per line; the returning forms are for one-off use.
inline void split_ws(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
}
inline std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  split_ws(s, out);
  return out;
}

inline void split_on(std::string_view s, char sep, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = s.find(sep, start);
    out.push_back(trim(s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start)));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
}
inline std::vector<std::string_view> split_on(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  split_on(s, sep, out);
  return out;
}

// A whole token as a double ("1.5", "-2e3", "+4", "nan", "inf"); nullopt unless every character is used.
inline std::optional<double> parse_double(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc{} || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

inline std::optional<std::uint64_t> parse_u64(std::string_view t) {
  if (t.empty()) return std::nullopt;
  std::uint64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc{} || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

// Quotes a token for messages, shortening hostile lengths. Only printable ASCII is echoed: every other byte
// (control characters, a binary file's bytes, also UTF-8) is written as \xNN, so a message never puts raw
// bytes on a technician's terminal.
inline std::string quote(std::string_view t) {
  static const char* kHex = "0123456789abcdef";
  std::string out = "'";
  const std::size_t n = t.size() > 40 ? 40 : t.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (t.size() > n) out += "…";
  out += "'";
  return out;
}

// True when `t` has a byte no text header holds (a control character other than tab/CR, or DEL).
inline bool has_binary_bytes(std::string_view t) {
  for (const char ch : t) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) return true;
  }
  return false;
}

// Little-endian scalar of `size` bytes at `p` as a double. kind: 'F' float, 'I' signed, 'U' unsigned.
inline double read_scalar_le(const char* p, char kind, std::size_t size) {
  std::uint64_t raw = 0;
  for (std::size_t i = 0; i < size; ++i) raw |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  if (kind == 'F') {
    if (size == 4) {
      const auto bits = static_cast<std::uint32_t>(raw);
      float f = 0.0f;
      static_assert(sizeof f == 4);
      std::memcpy(&f, &bits, 4);
      return static_cast<double>(f);
    }
    double d = 0.0;
    std::memcpy(&d, &raw, 8);
    return d;
  }
  if (kind == 'U') return static_cast<double>(raw);
  // Sign-extend.
  const unsigned shift = static_cast<unsigned>(64 - 8 * size);
  return static_cast<double>(static_cast<std::int64_t>(raw << shift) >> shift);
}

}  // namespace vf2::board::detail
