// Specification of vf2bench's report machinery: how every report's JSON is written (nlohmann), the one
// percentile definition of all benchmarks, and how targets state met/missed and by how much.
// Expected values are worked by hand in the comments.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "vf2/tools/json_out.hpp"

using vf2bench::Json;
using vf2::tools::json_text;

// The report documents are nlohmann::ordered_json (tools/common/include/vf2/tools/json_out.hpp): what
// is specified here is what vf2bench relies on of it — key order, numbers, null for non-finite
// values, escaping that round-trips, and the two layouts (pretty, one line).

TEST_CASE("report JSON: objects keep insertion order, assigning a key again replaces it in place") {
  Json o = Json::object();
  o["b"] = 1;
  o["a"] = nullptr;
  o["b"] = 2.5;
  CHECK(json_text(o, -1) == R"({"b":2.5,"a":null})");
  REQUIRE(o.contains("b"));
  CHECK(o.at("b").get<double>() == 2.5);
  CHECK_FALSE(o.contains("missing"));
  std::vector<std::string> keys;
  for (const auto& [key, value] : o.items()) keys.push_back(key);
  CHECK(keys == std::vector<std::string>{"b", "a"});
}

TEST_CASE("report JSON: integers exact, doubles shortest round-trip text, non-finite as null") {
  CHECK(json_text(Json(std::size_t{12'345'678'901})) == "12345678901");
  CHECK(json_text(Json(-7)) == "-7");
  CHECK(json_text(Json(0.1)) == "0.1");
  CHECK(json_text(Json(15.634167)) == "15.634167");
  CHECK(json_text(Json(5.0)) == "5.0");  // a double stays a double: Python reads 5.0, still == 5
  CHECK(Json::parse(json_text(Json(1.0 / 3.0))).get<double>() == 1.0 / 3.0);  // every bit survives
  CHECK(json_text(Json(std::numeric_limits<double>::quiet_NaN())) == "null");
  CHECK(json_text(Json(std::numeric_limits<double>::infinity())) == "null");
  CHECK(json_text(Json(-std::numeric_limits<double>::infinity())) == "null");
  CHECK(json_text(Json(true)) == "true");
  CHECK(json_text(Json()) == "null");
}

TEST_CASE("report JSON: strings with quotes, backslashes, control bytes and UTF-8 round-trip") {
  const std::string nasty = "a\"b\\c\nd\te\x01\x1f µs ≤ 20 \"quoted\" C:\\path";
  const std::string text = json_text(Json{{"k", nasty}}, -1);
  // Escaped as JSON requires (control bytes as \u00XX or their short forms), UTF-8 as it is.
  CHECK(text == "{\"k\":\"a\\\"b\\\\c\\nd\\te\\u0001\\u001f µs ≤ 20 \\\"quoted\\\" C:\\\\path\"}");
  CHECK(Json::parse(text).at("k").get<std::string>() == nasty);
  // Keys are escaped the same way.
  const std::string key = "x\"y\n";
  CHECK(Json::parse(json_text(Json{{key, 1}})).contains(key));
}

TEST_CASE("report JSON: invalid UTF-8 is replaced by U+FFFD instead of failing the report") {
  const std::string bad = std::string("cpu \xff\xfe model");
  const std::string text = json_text(Json(bad));
  CHECK(text == "\"cpu \xEF\xBF\xBD\xEF\xBF\xBD model\"");
  CHECK(Json::parse(text).get<std::string>() == "cpu \xEF\xBF\xBD\xEF\xBF\xBD model");
}

TEST_CASE("report JSON: pretty printing indents nested containers, empty containers stay on one line") {
  Json o = Json::object();
  o["a"] = Json::array({1, "x"});
  o["e"] = Json::object();
  o["f"] = Json::array();
  CHECK(json_text(o, 2) == "{\n  \"a\": [\n    1,\n    \"x\"\n  ],\n  \"e\": {},\n  \"f\": []\n}");
  CHECK(json_text(o, -1) == R"({"a":[1,"x"],"e":{},"f":[]})");
}

TEST_CASE("percentile: nearest rank at index round(p·(n−1)) of the sorted samples") {
  const std::vector<double> ten{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  CHECK(vf2bench::percentile_of_sorted(ten, 0.0) == 1);
  CHECK(vf2bench::percentile_of_sorted(ten, 0.50) == 6);   // round(4.5) = 5 → the 6th value
  CHECK(vf2bench::percentile_of_sorted(ten, 0.99) == 10);  // round(8.91) = 9
  CHECK(vf2bench::percentile_of_sorted(ten, 1.0) == 10);
  std::vector<double> hundred_one;
  for (int i = 0; i <= 100; ++i) hundred_one.push_back(i);
  CHECK(vf2bench::percentile_of_sorted(hundred_one, 0.50) == 50);
  CHECK(vf2bench::percentile_of_sorted(hundred_one, 0.99) == 99);
  CHECK(vf2bench::percentile_of_sorted(hundred_one, 0.999) == 100);  // round(99.9) = 100
  CHECK(vf2bench::percentile_of_sorted({}, 0.5) == 0);
}

TEST_CASE("median: middle value, or the mean of the two middle values, in any input order") {
  CHECK(vf2bench::median({5, 1, 3}) == 3);
  CHECK(vf2bench::median({4, 1, 3, 2}) == 2.5);
  CHECK(vf2bench::median({7}) == 7);
  CHECK(vf2bench::median({}) == 0);
}

TEST_CASE("distribution: n, mean, min, max and the percentiles of unsorted samples") {
  const vf2bench::Distribution d = vf2bench::distribution({8, 2, 6, 4});
  CHECK(d.n == 4);
  CHECK(d.mean == 5);
  CHECK(d.min == 2);
  CHECK(d.max == 8);
  CHECK(d.p50 == 6);   // sorted 2 4 6 8, index round(1.5) = 2 (not the median 5: nearest rank)
  CHECK(d.p99 == 8);   // index round(2.97) = 3
  CHECK(d.p999 == 8);
  CHECK(json_text(vf2bench::to_json(d, "ms"), -1) ==
        R"({"n":4,"mean_ms":5.0,"min_ms":2.0,"p50_ms":6.0,"p99_ms":8.0,"p999_ms":8.0,"max_ms":8.0})");
  const vf2bench::Distribution empty = vf2bench::distribution({});
  CHECK(empty.n == 0);
  CHECK(empty.max == 0);
}

TEST_CASE("Target: an upper limit missed says by what factor and how much over") {
  const vf2bench::Target t{"ours p99.9", 90.0, 20.0, "us", true};
  CHECK_FALSE(t.met());
  CHECK(t.ratio() == 4.5);
  CHECK(t.describe() == "ours p99.9: 90 us (target <= 20 us): MISSED by 4.5x (70 us over)");
}

TEST_CASE("Target: an upper limit met says how far below it") {
  const vf2bench::Target t{"cycle", 15.0, 20.0, "ms", true};
  CHECK(t.met());
  CHECK(t.describe() == "cycle: 15 ms (target <= 20 ms): met (25.0 % below the limit)");
  CHECK(json_text(t.to_json(), -1) ==
        R"({"name":"cycle","value":15.0,"limit":20.0,"unit":"ms","comparison":"<=","met":true,"ratio_to_limit":0.75})");
  CHECK(vf2bench::Target{"edge", 20.0, 20.0, "ms", true}.met());  // the limit itself is allowed
}

TEST_CASE("Target: a lower limit (a speed-up factor) met or missed") {
  const vf2bench::Target met{"brute / ours", 426.0, 300.0, "x", false};
  CHECK(met.met());
  CHECK(met.describe() == "brute / ours: 426 x (target >= 300 x): met (1.42x the minimum)");
  const vf2bench::Target missed{"kd / ours", 0.75, 3.0, "x", false};
  CHECK_FALSE(missed.met());
  CHECK(missed.ratio() == 0.25);
  CHECK(missed.describe() == "kd / ours: 0.75 x (target >= 3 x): MISSED: 0.25x of the minimum (2.25 x short)");
  CHECK(missed.to_json().at("comparison") == ">=");
  // A list of targets is a JSON array of the same objects, in order.
  const Json list = vf2bench::to_json(std::vector<vf2bench::Target>{met, missed});
  REQUIRE(list.size() == 2);
  CHECK(list[0].at("name") == "brute / ours");
  CHECK(list[1].at("met") == false);
}

TEST_CASE("format: printf into a string of any length") {
  CHECK(vf2bench::format("%d-%s", 3, "x") == "3-x");
  const std::string long_text(1000, 'a');
  CHECK(vf2bench::format("%s!", long_text.c_str()).size() == 1001);
  CHECK(vf2bench::format("%s", "").empty());
}
