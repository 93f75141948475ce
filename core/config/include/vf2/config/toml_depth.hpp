#pragma once
// A guard in front of the TOML parser: refuses a document with a dotted key (or table header) of more
// than kMaxKeyParts parts before toml++ sees it.
//
// Why: toml++ (3.x, the Debian package) limits the nesting of arrays and inline tables, but not the
// depth of the tables a dotted key creates — `a.a.a.…a = 1` with ~30,000 parts (or `[a.a.…a]`, or
// `"a"."a".…`) recurses once per part and overflows the stack: found while fuzzing the loader (a deep-nesting
// input run through the tests/fuzz target `config`),
// reproducers in tests/fuzz/regressions/config/. No vf2 configuration key has more than a handful of parts.
#include <cstddef>
#include <string>
#include <string_view>

#include "vf2/config/reader.hpp"

namespace vf2::config {

inline constexpr std::size_t kMaxKeyParts = 64;

// Scans `text` lexically (strings, multi-line strings and comments skipped). Returns true when every
// dotted key has at most kMaxKeyParts parts; otherwise records one error (file, line, what is allowed)
// in `diag` and returns false. Over-approximates: any run of key characters, dots, blanks and quoted
// segments on one line counts as one key, so it may only refuse documents with > 64 such dots in a row,
// which a valid number, date or real configuration never has.
[[nodiscard]] bool check_key_depth(std::string_view text, const std::string& file, Diagnostics& diag);

}  // namespace vf2::config
