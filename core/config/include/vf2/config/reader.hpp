#pragma once
// Typed, range-checked reading of TOML tables with precise diagnostics, and a schema recorder.
//
// Every section reader asks for its keys through a Section. Each request names the key, its unit,
// its default (if any), its allowed range and a one-line description; so
//  * a bad value yields a Diagnostic naming file, line, key, the value found and what is allowed;
//  * a key that no reader asked for yields "unknown key" (a typo never becomes a silent default);
//  * the same requests, recorded by a SchemaSink, generate the reference document of every key.
#include <toml++/toml.h>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vf2/core/types.hpp"

namespace vf2::config {

struct Diagnostic {
  std::string file;
  std::int64_t line = 0;    // 0 when the key is missing (no source position)
  std::string key;          // dotted path, e.g. robot.joints[2].max_deg
  std::string value;        // the value found, as written ("" when missing)
  std::string message;      // what is wrong and what is allowed
};
[[nodiscard]] std::string format(const Diagnostic& d);

struct Diagnostics {
  std::vector<Diagnostic> errors;
  std::vector<Diagnostic> warnings;
  [[nodiscard]] bool ok() const { return errors.empty(); }
  [[nodiscard]] std::string to_string() const;  // every error, then every warning, one per line
};

// Thrown only by the convenience loaders at init time; carries every diagnostic found.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(Diagnostics d);
  const Diagnostics& diagnostics() const { return diag_; }
 private:
  Diagnostics diag_;
};

struct Range {
  double min = -1e300;
  double max = 1e300;
  bool min_exclusive = false;
  bool max_exclusive = false;
  [[nodiscard]] bool contains(double v) const;
  [[nodiscard]] std::string describe() const;
};

// One documented key, as recorded for the reference document.
struct KeyDoc {
  std::string path;         // dotted, with [] for arrays of tables
  std::string type;         // "number", "integer", "string", "bool", "array[3] of number", ...
  std::string unit;
  std::string default_value;  // "" = required
  std::string allowed;
  std::string doc;
};
struct SchemaSink {
  std::vector<KeyDoc> keys;
  void record(KeyDoc k);
};

// The effective value of every key read (given or defaulted): `vf2ctl show` and `vf2ctl diff`.
struct EffectiveValue {
  std::string path;   // dotted, with [i] for array elements
  std::string value;  // TOML-like rendering
  bool defaulted = false;
};
struct ValueSink {
  std::vector<EffectiveValue> values;
};

struct Key {
  std::string_view name;
  std::string_view unit = "";
  std::string_view doc = "";
};

class Section {
 public:
  // `table` may be null (section absent: every key takes its default, required keys are reported).
  Section(const toml::table* table, std::string path, std::string file, Diagnostics* diag,
          SchemaSink* schema = nullptr, std::int64_t line = 0);

  [[nodiscard]] double number(Key k, std::optional<double> def, Range r = {});
  [[nodiscard]] std::int64_t integer(Key k, std::optional<std::int64_t> def, Range r = {});
  [[nodiscard]] bool boolean(Key k, std::optional<bool> def);
  [[nodiscard]] std::string string(Key k, std::optional<std::string> def);
  // A string that must be one of `choices`; returns its index (or the default's).
  [[nodiscard]] std::size_t choice(Key k, const std::vector<std::string_view>& choices,
                                   std::optional<std::size_t> def);
  [[nodiscard]] Vec3 vec3(Key k, std::optional<Vec3> def, Range r = {});
  // A fixed-length numeric array (e.g. one value per joint).
  [[nodiscard]] std::vector<double> numbers(Key k, std::size_t count, std::optional<std::vector<double>> def,
                                            Range r = {});

  [[nodiscard]] Section sub(Key k);
  // Calls `each` for every table of an array of tables; returns how many there were.
  std::size_t tables(Key k, std::size_t max_count, const std::function<void(Section&, std::size_t)>& each,
                     bool required = false);

  // A key that was valid once and is not any more: finish() refuses it (if present) with `why`, which names
  // its replacement, instead of "unknown key". Not recorded in the schema.
  void retired(std::string_view key, std::string why);

  // Reports every key present in the table that no reader asked for (a retired one with its reason).
  void finish();

  void error(std::string_view key, std::string message, std::string value = "");
  void warning(std::string_view key, std::string message, std::string value = "");
  [[nodiscard]] bool present() const { return table_ != nullptr; }
  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] Diagnostics& diagnostics() { return *diag_; }
  [[nodiscard]] SchemaSink* schema() { return schema_; }
  [[nodiscard]] std::int64_t line_of(std::string_view key) const;
  // Records the effective value of every key read from here on (children inherit the sink).
  void set_value_sink(ValueSink* sink) { values_ = sink; }

 private:
  void value(std::string_view key, std::string rendered, bool defaulted);
  double number_impl(Key k, std::optional<double> def, Range r);
  std::int64_t integer_impl(Key k, std::optional<std::int64_t> def, Range r);
  bool boolean_impl(Key k, std::optional<bool> def);
  std::string string_impl(Key k, std::optional<std::string> def);
  std::size_t choice_impl(Key k, const std::vector<std::string_view>& choices, std::optional<std::size_t> def);
  std::vector<double> numbers_impl(Key k, std::size_t count, std::optional<std::vector<double>> def, Range r);
  const toml::node* lookup(std::string_view key);
  std::string full(std::string_view key) const;
  void doc(Key k, std::string type, std::string def, std::string allowed);

  const toml::table* table_;
  std::string path_;
  std::string file_;
  Diagnostics* diag_;
  SchemaSink* schema_;
  std::int64_t line_;
  std::vector<std::string> seen_;
  std::vector<std::pair<std::string, std::string>> retired_;  // key, why
  ValueSink* values_ = nullptr;
};

// Parses TOML text. On a syntax error, returns nullopt and records a Diagnostic with its line.
[[nodiscard]] std::optional<toml::table> parse_toml(std::string_view text, const std::string& file, Diagnostics& diag);

// Renders a node's value the way it was written, for messages (a float as its shortest round-trip decimal:
// `0.3`, never `0.29999999999999999`).
[[nodiscard]] std::string render(const toml::node& n);
// A computed number for a message, 10 significant digits (%.10g).
[[nodiscard]] std::string format_number(double v);
// A user's number echoed back, or any value that must read as it was typed: the shortest decimal that
// reads back as the same double (0.3 -> "0.3", 1e-7 -> "1e-07", 120 -> "120"). Every reader and tool uses it.
[[nodiscard]] std::string echo_number(double v);
[[nodiscard]] std::string echo_number(float v);  // the shortest decimal of the float (0.1f -> "0.1")

// The nearest of `candidates` to a misspelt `word` by edit distance (insertions, deletions, substitutions and
// swaps of two neighbours; case-insensitive), if it is close enough to be a likely typo (distance ≤ max(1, |word|/3)); "" otherwise. Ties: the first candidate.
[[nodiscard]] std::string nearest_key(std::string_view word, const std::vector<std::string>& candidates);
// "; did you mean 'k_f_n'?" or "" — the suffix every unknown-name message appends.
[[nodiscard]] std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace vf2::config
