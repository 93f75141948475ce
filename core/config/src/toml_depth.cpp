#include "vf2/config/toml_depth.hpp"

#include <cstdint>

namespace vf2::config {
namespace {

bool bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

}  // namespace

bool check_key_depth(std::string_view text, const std::string& file, Diagnostics& diag) {
  std::size_t dots_in_run = 0;  // dots of the current run of key-like characters
  std::int64_t line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  // Skips from an opening quote at i to just past its closing quote (same line only for the single-line
  // forms, any lines for the triple-quoted ones). Newlines inside multi-line strings are counted.
  const auto skip_string = [&](char quote) {
    const bool multi = i + 2 < n && text[i + 1] == quote && text[i + 2] == quote;
    const bool literal = quote == '\'';
    i += multi ? 3 : 1;
    while (i < n) {
      const char c = text[i];
      if (c == '\n') {
        if (!multi) return;  // unterminated single-line string: the parser reports it
        ++line;
      }
      if (c == '\\' && !literal) {
        i += 2;
        continue;
      }
      if (c == quote && (!multi || (i + 2 < n && text[i + 1] == quote && text[i + 2] == quote))) {
        i += multi ? 3 : 1;
        return;
      }
      ++i;
    }
  };
  while (i < n) {
    const char c = text[i];
    if (c == '"' || c == '\'') {
      skip_string(c);  // a quoted key part continues the run
      continue;
    }
    if (c == '.') {
      if (++dots_in_run >= kMaxKeyParts) {
        diag.errors.push_back({file, line, "", "",
                               "a dotted key or table header with more than " + std::to_string(kMaxKeyParts) +
                                   " parts: refused before parsing (tables nested that deep would exhaust the "
                                   "parser's stack; no configuration key is longer than a few parts)"});
        return false;
      }
    } else if (c == '#') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    } else if (c == '\n') {
      ++line;
      dots_in_run = 0;
    } else if (!bare_key_char(c) && c != ' ' && c != '\t') {
      dots_in_run = 0;  // '=', ',', '[', ']', '{', '}', … end a key
    }
    ++i;
  }
  return true;
}

}  // namespace vf2::config
