#pragma once
// How the command-line tools write JSON: nlohmann::ordered_json documents (keys stay in the order the
// code sets them, so a document reads top-down and two runs diff line by line), turned into text one
// way everywhere. No tool escapes strings or prints JSON punctuation by hand.
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace vf2::tools {

using Json = nlohmann::ordered_json;

// The text of `doc`, `indent` spaces per level (-1: one line, no spaces). Strings with invalid UTF-8
// (a file name or a message quoting the input) get U+FFFD for the bad bytes instead of an exception.
// Non-finite numbers are written as null (JSON has neither NaN nor Inf; nlohmann's rule).
[[nodiscard]] inline std::string json_text(const Json& doc, int indent = 2) {
  return doc.dump(indent, ' ', false, Json::error_handler_t::replace);
}

// A float32 as the double of its shortest decimal text: 0.1f is written 0.1, not 0.10000000149011612
// (map points are float32; the JSON should show the number the float stands for).
[[nodiscard]] inline double float_value(float v) {
  if (!std::isfinite(v)) return static_cast<double>(v);
  char buf[32];
  const auto printed = std::to_chars(buf, buf + sizeof buf, v);
  double out = static_cast<double>(v);
  if (printed.ec == std::errc{}) (void)std::from_chars(buf, printed.ptr, out);
  return out;
}

// `v` rounded to `decimals` places, for values whose resolution is known (mm to 0.1 µm, a rotation
// matrix to 1e-9): the document then shows the digits that mean something.
[[nodiscard]] inline double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

}  // namespace vf2::tools
