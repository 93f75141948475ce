#include "vf2/config/reader.hpp"

#include "vf2/config/toml_depth.hpp"

#include <algorithm>
#include <cmath>
#include <charconv>
#include <sstream>

namespace vf2::config {

std::string format(const Diagnostic& d) {
  std::string out = d.file;
  if (d.line > 0) out += ":" + std::to_string(d.line);
  out += ": ";
  if (!d.key.empty()) out += "key '" + d.key + "'";
  if (!d.value.empty()) out += d.key.empty() ? "'" + d.value + "'" : " = " + d.value;  // a line, for line formats
  if (!d.key.empty() || !d.value.empty()) out += ": ";
  out += d.message;
  return out;
}

std::string Diagnostics::to_string() const {
  std::string out;
  for (const auto& e : errors) out += "error: " + format(e) + "\n";
  for (const auto& w : warnings) out += "warning: " + format(w) + "\n";
  return out;
}

ConfigError::ConfigError(Diagnostics d)
    : std::runtime_error(d.errors.empty() ? std::string("configuration error") : format(d.errors.front())),
      diag_(std::move(d)) {}

std::string format_number(double v) {
  char buf[64];
  // As printf's %.10g (the standard specifies to_chars with a precision that way), without <cstdio>.
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, v, std::chars_format::general, 10);
  *r.ptr = '\0';
  return buf;
}

std::string echo_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, v);  // no precision: the shortest round-trip form
  *r.ptr = '\0';
  return buf;
}

std::string echo_number(float v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, v);
  *r.ptr = '\0';
  return buf;
}

namespace {
// Edit distance with adjacent transpositions (optimal string alignment): insert, delete, substitute or swap
// two neighbours, each 1 — "robto" is one typo away from "robot", not two.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
  std::vector<std::size_t> before(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        cur[j] = std::min(cur[j], before[j - 2] + 1);
    }
    std::swap(before, prev);
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string nearest_key(std::string_view word, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(1, word.size() / 3);
  std::string best;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d && c != word) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string n = nearest_key(word, candidates);
  return n.empty() ? std::string() : "; did you mean '" + n + "'?";
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_min = min > -1e299;
  const bool has_max = max < 1e299;
  if (has_min && has_max)
    return std::string(min_exclusive ? "(" : "[") + format_number(min) + ", " + format_number(max) +
           (max_exclusive ? ")" : "]");
  if (has_min) return std::string(min_exclusive ? "> " : ">= ") + format_number(min);
  if (has_max) return std::string(max_exclusive ? "< " : "<= ") + format_number(max);
  return "any finite number";
}

void SchemaSink::record(KeyDoc k) {
  // Arrays of tables are visited once per element; document each path once.
  for (const auto& existing : keys)
    if (existing.path == k.path) return;
  keys.push_back(std::move(k));
}

std::string render(const toml::node& n) {
  if (auto s = n.as_string()) return "\"" + s->get() + "\"";
  if (n.is_table()) return "(a table)";
  if (auto f = n.as_floating_point()) {
    // A TOML float is written with a point or an exponent: keep `5.0` reading as 5.0, not as the integer 5.
    std::string t = echo_number(f->get());
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  }
  if (auto a = n.as_array(); a != nullptr && !a->is_array_of_tables()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + render(*a->get(i));
    out += "]";
    if (out.size() > 80) out = out.substr(0, 77) + "...";
    return out;
  }
  std::ostringstream os;
  n.visit([&os](const auto& v) { os << v; });
  std::string s = os.str();
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

namespace {
std::string strip_indices(const std::string& path) {
  // robot.frames[3].theta_deg -> robot.frames[].theta_deg, for the schema document
  std::string out;
  bool in_index = false;
  for (char c : path) {
    if (c == '[') { in_index = true; out += "[]"; continue; }
    if (c == ']') { in_index = false; continue; }
    if (!in_index) out += c;
  }
  return out;
}
}  // namespace

Section::Section(const toml::table* table, std::string path, std::string file, Diagnostics* diag,
                 SchemaSink* schema, std::int64_t line)
    : table_(table), path_(std::move(path)), file_(std::move(file)), diag_(diag), schema_(schema), line_(line) {
  if (table_ != nullptr && line_ == 0) line_ = static_cast<std::int64_t>(table_->source().begin.line);
}

std::string Section::full(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool Section::has(std::string_view key) const { return table_ != nullptr && table_->contains(key); }

std::int64_t Section::line_of(std::string_view key) const {
  if (table_ == nullptr) return line_;
  if (const toml::node* n = table_->get(key)) return static_cast<std::int64_t>(n->source().begin.line);
  return line_;
}

const toml::node* Section::lookup(std::string_view key) {
  seen_.emplace_back(key);
  if (table_ == nullptr) return nullptr;
  return table_->get(key);
}

void Section::error(std::string_view key, std::string message, std::string value) {
  diag_->errors.push_back(Diagnostic{file_, line_of(key), key.empty() ? path_ : full(key), std::move(value),
                                     std::move(message)});
}

void Section::warning(std::string_view key, std::string message, std::string value) {
  diag_->warnings.push_back(Diagnostic{file_, line_of(key), key.empty() ? path_ : full(key), std::move(value),
                                       std::move(message)});
}

void Section::doc(Key k, std::string type, std::string def, std::string allowed) {
  if (schema_ == nullptr) return;
  schema_->record(KeyDoc{strip_indices(full(k.name)), std::move(type), std::string(k.unit), std::move(def),
                         std::move(allowed), std::string(k.doc)});
}

void Section::value(std::string_view key, std::string rendered, bool defaulted) {
  if (values_ != nullptr) values_->values.push_back(EffectiveValue{full(key), std::move(rendered), defaulted});
}

double Section::number(Key k, std::optional<double> def, Range r) {
  const double v = number_impl(k, def, r);
  value(k.name, format_number(v), !has(k.name));
  return v;
}

double Section::number_impl(Key k, std::optional<double> def, Range r) {
  doc(k, "number", def ? format_number(*def) : "", r.describe());
  const toml::node* n = lookup(k.name);
  if (n == nullptr) {
    if (!def) { error(k.name, "required number is missing; allowed: " + r.describe()); return 0.0; }
    return *def;
  }
  std::optional<double> v;
  if (auto f = n->as_floating_point()) v = f->get();
  else if (auto i = n->as_integer()) v = static_cast<double>(i->get());
  if (!v) {
    error(k.name, "expected a number" + (k.unit.empty() ? std::string() : " in " + std::string(k.unit)) +
                      "; allowed: " + r.describe(), render(*n));
    return def.value_or(0.0);
  }
  if (!r.contains(*v)) {
    error(k.name, "out of range; allowed: " + r.describe() + (k.unit.empty() ? "" : " " + std::string(k.unit)),
          render(*n));
    return def.value_or(0.0);
  }
  return *v;
}

std::int64_t Section::integer(Key k, std::optional<std::int64_t> def, Range r) {
  const std::int64_t v = integer_impl(k, def, r);
  value(k.name, std::to_string(v), !has(k.name));
  return v;
}

std::int64_t Section::integer_impl(Key k, std::optional<std::int64_t> def, Range r) {
  doc(k, "integer", def ? std::to_string(*def) : "", r.describe());
  const toml::node* n = lookup(k.name);
  if (n == nullptr) {
    if (!def) { error(k.name, "required integer is missing; allowed: " + r.describe()); return 0; }
    return *def;
  }
  auto i = n->as_integer();
  if (!i) {
    error(k.name, "expected an integer; allowed: " + r.describe(), render(*n));
    return def.value_or(0);
  }
  if (!r.contains(static_cast<double>(i->get()))) {
    error(k.name, "out of range; allowed: " + r.describe(), render(*n));
    return def.value_or(0);
  }
  return i->get();
}

bool Section::boolean(Key k, std::optional<bool> def) {
  const bool v = boolean_impl(k, def);
  value(k.name, v ? "true" : "false", !has(k.name));
  return v;
}

bool Section::boolean_impl(Key k, std::optional<bool> def) {
  doc(k, "bool", def ? (*def ? "true" : "false") : "", "true | false");
  const toml::node* n = lookup(k.name);
  if (n == nullptr) {
    if (!def) { error(k.name, "required boolean is missing; allowed: true | false"); return false; }
    return *def;
  }
  auto b = n->as_boolean();
  if (!b) {
    error(k.name, "expected true or false", render(*n));
    return def.value_or(false);
  }
  return b->get();
}

std::string Section::string(Key k, std::optional<std::string> def) {
  std::string v = string_impl(k, std::move(def));
  value(k.name, "\"" + v + "\"", !has(k.name));
  return v;
}

std::string Section::string_impl(Key k, std::optional<std::string> def) {
  doc(k, "string", def ? "\"" + *def + "\"" : "", "text");
  const toml::node* n = lookup(k.name);
  if (n == nullptr) {
    if (!def) { error(k.name, "required string is missing"); return {}; }
    return *def;
  }
  auto s = n->as_string();
  if (!s) {
    error(k.name, "expected a string", render(*n));
    return def.value_or("");
  }
  return s->get();
}

std::size_t Section::choice(Key k, const std::vector<std::string_view>& choices, std::optional<std::size_t> def) {
  const std::size_t v = choice_impl(k, choices, def);
  if (v < choices.size()) value(k.name, "\"" + std::string(choices[v]) + "\"", !has(k.name));
  return v;
}

std::size_t Section::choice_impl(Key k, const std::vector<std::string_view>& choices, std::optional<std::size_t> def) {
  std::string allowed;
  for (std::size_t i = 0; i < choices.size(); ++i) allowed += (i ? " | " : "") + std::string(choices[i]);
  doc(k, "string", def ? "\"" + std::string(choices[*def]) + "\"" : "", allowed);
  const toml::node* n = lookup(k.name);
  if (n == nullptr) {
    if (!def) { error(k.name, "required choice is missing; allowed: " + allowed); return 0; }
    return *def;
  }
  auto s = n->as_string();
  if (s) {
    for (std::size_t i = 0; i < choices.size(); ++i)
      if (s->get() == choices[i]) return i;
  }
  std::vector<std::string> names(choices.begin(), choices.end());
  error(k.name, "not one of the allowed values; allowed: " + allowed + (s ? did_you_mean(s->get(), names) : ""),
        render(*n));
  return def.value_or(0);
}

std::vector<double> Section::numbers(Key k, std::size_t count, std::optional<std::vector<double>> def, Range r) {
  std::vector<double> v = numbers_impl(k, count, std::move(def), r);
  std::string text = "[";
  for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + format_number(v[i]);
  value(k.name, text + "]", !has(k.name));
  return v;
}

std::vector<double> Section::numbers_impl(Key k, std::size_t count, std::optional<std::vector<double>> def, Range r) {
  std::string def_text;
  if (def) {
    def_text = "[";
    for (std::size_t i = 0; i < def->size(); ++i) def_text += (i ? ", " : "") + format_number((*def)[i]);
    def_text += "]";
  }
  doc(k, "array[" + std::to_string(count) + "] of number", def_text, r.describe());
  const toml::node* n = lookup(k.name);
  std::vector<double> fallback = def.value_or(std::vector<double>(count, 0.0));
  if (n == nullptr) {
    if (!def) error(k.name, "required array of " + std::to_string(count) + " numbers is missing");
    return fallback;
  }
  auto arr = n->as_array();
  if (!arr || arr->size() != count) {
    error(k.name, "expected an array of exactly " + std::to_string(count) + " numbers", render(*n));
    return fallback;
  }
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const toml::node& e = *arr->get(i);
    std::optional<double> v;
    if (auto f = e.as_floating_point()) v = f->get();
    else if (auto in = e.as_integer()) v = static_cast<double>(in->get());
    if (!v || !r.contains(*v)) {
      error(k.name, "element " + std::to_string(i) + (v ? " out of range" : " is not a number") +
                        "; allowed: " + r.describe(), render(e));
      return fallback;
    }
    out[i] = *v;
  }
  return out;
}

Vec3 Section::vec3(Key k, std::optional<Vec3> def, Range r) {
  std::optional<std::vector<double>> d;
  if (def) d = std::vector<double>{(*def)[0], (*def)[1], (*def)[2]};
  const auto v = numbers(k, 3, d, r);
  return Vec3(v[0], v[1], v[2]);
}

Section Section::sub(Key k) {
  doc(k, "table", "", "");
  const toml::node* n = lookup(k.name);
  const toml::table* t = nullptr;
  if (n != nullptr) {
    t = n->as_table();
    if (t == nullptr) error(k.name, "expected a table", render(*n));
  }
  Section child(t, full(k.name), file_, diag_, schema_, t ? 0 : line_);
  child.values_ = values_;
  return child;
}

std::size_t Section::tables(Key k, std::size_t max_count, const std::function<void(Section&, std::size_t)>& each,
                            bool required) {
  const toml::node* n = lookup(k.name);
  if (n == nullptr) {
    if (required) error(k.name, "required array of tables [[" + full(k.name) + "]] is missing");
    if (schema_ != nullptr) {
      // Document the element keys even when the array is absent.
      Section proto(nullptr, full(k.name) + "[]", file_, diag_, schema_, line_);
      Diagnostics scratch;
      proto.diag_ = &scratch;
      each(proto, 0);
    }
    return 0;
  }
  auto arr = n->as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) {
    error(k.name, "expected an array of tables [[" + full(k.name) + "]]", render(*n));
    return 0;
  }
  if (arr->size() > max_count) {
    error(k.name, "too many entries: " + std::to_string(arr->size()) + "; at most " + std::to_string(max_count));
    return 0;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    Section s(arr->get(i)->as_table(), full(k.name) + "[" + std::to_string(i) + "]", file_, diag_, schema_);
    s.values_ = values_;
    each(s, i);
    s.finish();
  }
  return arr->size();
}

void Section::retired(std::string_view key, std::string why) { retired_.emplace_back(std::string(key), std::move(why)); }

void Section::finish() {
  if (table_ == nullptr) return;
  for (const auto& [key, node] : *table_) {
    const std::string_view name = key.str();
    if (std::find(seen_.begin(), seen_.end(), name) == seen_.end()) {
      const auto old = std::find_if(retired_.begin(), retired_.end(), [&](const auto& r) { return r.first == name; });
      if (old != retired_.end()) {
        diag_->errors.push_back(Diagnostic{file_, static_cast<std::int64_t>(node.source().begin.line), full(name),
                                           render(node), "retired key: " + old->second});
        continue;
      }
      diag_->errors.push_back(Diagnostic{file_, static_cast<std::int64_t>(node.source().begin.line), full(name),
                                         render(node),
                                         "unknown key (misspelt, or not valid in this section)" +
                                             did_you_mean(name, seen_)});
    }
  }
}

std::optional<toml::table> parse_toml(std::string_view text, const std::string& file, Diagnostics& diag) {
  // Deep dotted keys overflow toml++'s stack (found fuzzing, tests/fuzz targets config and flash_store):
  // every caller gets them refused here, before toml++ sees the text.
  if (!check_key_depth(text, file, diag)) return std::nullopt;
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    diag.errors.push_back(Diagnostic{file, static_cast<std::int64_t>(e.source().begin.line), "", "",
                                     "TOML syntax error: " + std::string(e.description())});
    return std::nullopt;
  }
}

}  // namespace vf2::config
