// Specification of vf2bench's report machinery: the JSON writer every report goes through, the one
// percentile definition of all benchmarks, and how targets state met/missed and by how much.
// Expected values are worked by hand in the comments.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bench_json.hpp"
#include "bench_stats.hpp"

using vf2bench::Json;

TEST_CASE("Json: objects keep insertion order and set() replaces in place") {
  Json o = Json::object();
  o.set("b", 1).set("a", Json()).set("b", 2.5);
  CHECK(o.dump(0) == R"({"b":2.5,"a":null})");
  REQUIRE(o.find("b") != nullptr);
  CHECK(o.find("b")->number() == 2.5);
  CHECK(o.find("missing") == nullptr);
  CHECK(o.keys() == std::vector<std::string>{"b", "a"});
}

TEST_CASE("Json: scalars — integers exact, doubles to 9 significant digits, non-finite as null") {
  CHECK(Json(std::size_t{12'345'678'901}).dump() == "12345678901");
  CHECK(Json(-7).dump() == "-7");
  CHECK(Json(0.1).dump() == "0.1");
  CHECK(Json(1.0 / 3.0).dump() == "0.333333333");
  CHECK(Json(15.634167).dump() == "15.634167");
  CHECK(Json(1e-7).dump() == "1e-07");
  CHECK(Json(std::numeric_limits<double>::quiet_NaN()).dump() == "null");
  CHECK(Json(std::numeric_limits<double>::infinity()).dump() == "null");
  CHECK(Json(true).dump() == "true");
  CHECK(Json(false).dump() == "false");
  CHECK(Json().dump() == "null");
  CHECK(std::isnan(Json("text").number()));
  CHECK(Json(42).number() == 42.0);
}

TEST_CASE("Json: strings are escaped (quote, backslash, newline, tab, other control bytes)") {
  CHECK(Json("a\"b\\c\nd\te\x01").dump() == R"("a\"b\\c\nd\te\u0001")");
  CHECK(Json("µs ≤ 20").dump() == "\"µs ≤ 20\"");  // UTF-8 passes through
  CHECK(vf2bench::json_escape("plain") == "plain");
}

TEST_CASE("Json: pretty printing indents nested containers, empty containers stay on one line") {
  Json o = Json::object();
  Json a = Json::array();
  a.push(1).push("x");
  o.set("a", std::move(a));
  o.set("e", Json::object());
  o.set("f", Json::array());
  CHECK(o.dump(2) == "{\n  \"a\": [\n    1,\n    \"x\"\n  ],\n  \"e\": {},\n  \"f\": []\n}");
  CHECK(o.dump(0) == R"({"a":[1,"x"],"e":{},"f":[]})");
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
  CHECK(vf2bench::to_json(d, "ms").dump(0) ==
        R"({"n":4,"mean_ms":5,"min_ms":2,"p50_ms":6,"p99_ms":8,"p999_ms":8,"max_ms":8})");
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
  CHECK(t.to_json().dump(0) ==
        R"({"name":"cycle","value":15,"limit":20,"unit":"ms","comparison":"<=","met":true,"ratio_to_limit":0.75})");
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
  CHECK(missed.to_json().find("comparison")->string() == ">=");
}

TEST_CASE("format: printf into a string of any length") {
  CHECK(vf2bench::format("%d-%s", 3, "x") == "3-x");
  const std::string long_text(1000, 'a');
  CHECK(vf2bench::format("%s!", long_text.c_str()).size() == 1001);
  CHECK(vf2bench::format("%s", "").empty());
}
