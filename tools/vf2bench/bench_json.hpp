#pragma once
// A small JSON value for the vf2bench reports: built by the benchmarks, written once at the end.
// Objects keep their keys in insertion order (the report reads top-down as the run happened).
// Non-finite numbers are written as null (JSON has no NaN/Inf).
#include <cstdint>
#include <string>
#include <vector>

namespace vf2bench {

class Json {
 public:
  enum class Kind : std::uint8_t { Null, Bool, Integer, Number, String, Array, Object };

  // Implicit on purpose: report code reads like `obj.set("p50_us", p50)`.
  Json() = default;  // null
  Json(bool v) : kind_(Kind::Bool), bool_(v) {}
  Json(int v) : kind_(Kind::Integer), int_(v) {}
  Json(long v) : kind_(Kind::Integer), int_(v) {}
  Json(long long v) : kind_(Kind::Integer), int_(v) {}
  Json(unsigned v) : kind_(Kind::Integer), int_(v) {}
  Json(unsigned long v) : kind_(Kind::Integer), int_(static_cast<long long>(v)) {}
  Json(unsigned long long v) : kind_(Kind::Integer), int_(static_cast<long long>(v)) {}
  Json(double v) : kind_(Kind::Number), number_(v) {}
  Json(std::string v) : kind_(Kind::String), string_(std::move(v)) {}
  Json(const char* v) : kind_(Kind::String), string_(v) {}

  static Json object() { Json j; j.kind_ = Kind::Object; return j; }
  static Json array() { Json j; j.kind_ = Kind::Array; return j; }

  // Object: sets `key` (replacing an existing value). Returns *this for chaining.
  Json& set(const std::string& key, Json value);
  // Array: appends.
  Json& push(Json value);

  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] bool is_null() const { return kind_ == Kind::Null; }
  // Object member or nullptr.
  [[nodiscard]] const Json* find(const std::string& key) const;
  [[nodiscard]] const std::vector<Json>& items() const { return items_; }  // array elements / object values
  [[nodiscard]] const std::vector<std::string>& keys() const { return keys_; }
  [[nodiscard]] double number() const;  // Integer or Number; NaN otherwise
  [[nodiscard]] bool boolean() const { return kind_ == Kind::Bool && bool_; }
  [[nodiscard]] const std::string& string() const { return string_; }

  // Pretty-printed with `indent` spaces per level (0: one line).
  [[nodiscard]] std::string dump(int indent = 2) const;

 private:
  void write(std::string& out, int indent, int depth) const;

  Kind kind_ = Kind::Null;
  bool bool_ = false;
  long long int_ = 0;
  double number_ = 0.0;
  std::string string_;
  std::vector<std::string> keys_;  // object keys, parallel to items_
  std::vector<Json> items_;
};

std::string json_escape(const std::string& s);

}  // namespace vf2bench
