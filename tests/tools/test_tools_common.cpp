// Specification of tools/common: the exit-code convention of parse_command_line, the whole_number
// option check (accepts, refuses, and what the message says), and the JSON helpers for numbers.
#include <catch2/catch.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "vf2/tools/cli_main.hpp"
#include "vf2/tools/json_out.hpp"

namespace {

// An app with a whole-number option --n in 20..100000 (default 1000) and a list --sizes of 1..100 each.
struct TestApp {
  CLI::App app{"test", "prog"};
  long n = 1000;
  std::vector<std::size_t> sizes;
  TestApp() {
    app.add_option("--n", n)->check(vf2::tools::whole_number(20L, 100'000L));
    app.add_option("--sizes", sizes)->delimiter(',')->check(vf2::tools::whole_number<std::size_t>(1, 100));
  }
};

std::vector<char*> argv_of(std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return argv;
}

// parse_command_line's verdict on `args` (after the program name); `t` keeps the parsed values.
std::optional<int> verdict(TestApp& t, std::vector<std::string> args) {
  args.insert(args.begin(), "prog");
  auto argv = argv_of(args);
  return vf2::tools::parse_command_line(t.app, static_cast<int>(argv.size()), argv.data());
}

// The message CLI11 reports for `args` ("" when they parse).
std::string error_of(std::vector<std::string> args) {
  TestApp t;
  args.insert(args.begin(), "prog");
  auto argv = argv_of(args);
  try {
    t.app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("parse_command_line: go on after a good command line, 0 after --help, 2 after a usage error") {
  TestApp ok;
  CHECK_FALSE(verdict(ok, {"--n", "20"}).has_value());
  CHECK(ok.n == 20);
  TestApp untouched;
  CHECK_FALSE(verdict(untouched, {}).has_value());
  CHECK(untouched.n == 1000);  // not given: the default stays
  TestApp help, unknown, missing, out_of_range;
  CHECK(verdict(help, {"--help"}) == 0);
  CHECK(verdict(unknown, {"--frobnicate"}) == vf2::tools::kExitUsage);
  CHECK(verdict(missing, {"--n"}) == vf2::tools::kExitUsage);  // value missing
  CHECK(verdict(out_of_range, {"--n", "5"}) == vf2::tools::kExitUsage);
}

TEST_CASE("whole_number: the bounds are inclusive, outside them, fractions and text are refused by name") {
  CHECK(error_of({"--n", "20"}).empty());
  CHECK(error_of({"--n", "100000"}).empty());
  CHECK(error_of({"--n", "19"}) == "--n: '19' is not a whole number in 20..100000");
  CHECK(error_of({"--n", "100001"}) == "--n: '100001' is not a whole number in 20..100000");
  CHECK(error_of({"--n", "-1"}) == "--n: '-1' is not a whole number in 20..100000");
  CHECK(error_of({"--n", "25.5"}) == "--n: '25.5' is not a whole number in 20..100000");
  CHECK(error_of({"--n", "30x"}) == "--n: '30x' is not a whole number in 20..100000");
  CHECK(error_of({"--n", "x"}) == "--n: 'x' is not a whole number in 20..100000");
}

TEST_CASE("whole_number: each entry of a comma list is checked, unsigned refuses negatives") {
  TestApp t;
  CHECK_FALSE(verdict(t, {"--sizes", "1,50,100"}).has_value());
  CHECK(t.sizes == std::vector<std::size_t>{1, 50, 100});
  CHECK(error_of({"--sizes", "10,x"}) == "--sizes: 'x' is not a whole number in 1..100");
  CHECK(error_of({"--sizes", "0"}) == "--sizes: '0' is not a whole number in 1..100");
  CHECK(error_of({"--sizes", "-5"}) == "--sizes: '-5' is not a whole number in 1..100");
  CHECK(error_of({"--sizes", "5,101"}) == "--sizes: '101' is not a whole number in 1..100");
}

TEST_CASE("float_value: a float32 is written as its shortest decimal, not its double expansion") {
  using vf2::tools::Json;
  using vf2::tools::json_text;
  CHECK(json_text(Json(static_cast<double>(0.1f))) == "0.10000000149011612");  // what it would be
  CHECK(json_text(Json(vf2::tools::float_value(0.1f))) == "0.1");
  CHECK(json_text(Json(vf2::tools::float_value(-2.5f))) == "-2.5");
  CHECK(json_text(Json(vf2::tools::float_value(16777217.0f))) == "16777216.0");  // 2^24 + 1 is not a float
  CHECK(json_text(Json(vf2::tools::float_value(std::numeric_limits<float>::infinity()))) == "null");
}

TEST_CASE("rounded: to a number of decimal places, half away from zero") {
  CHECK(vf2::tools::rounded(812.123456, 4) == 812.1235);
  CHECK(vf2::tools::rounded(-0.00005, 4) == -0.0001);
  CHECK(vf2::tools::rounded(6.123233995736766e-17, 9) == 0.0);
  CHECK(vf2::tools::json_text(vf2::tools::Json(vf2::tools::rounded(0.70710678118, 9))) == "0.707106781");
}
