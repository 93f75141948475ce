// The TOML key-depth guard added for the fuzz finding in target `config` (core/config toml_depth.hpp).
#include <string>

#include <catch2/catch.hpp>

#include "vf2/config/config.hpp"
#include "vf2/config/toml_depth.hpp"

namespace {

std::string dotted_key(std::size_t parts) {
  std::string k = "k";
  for (std::size_t i = 1; i < parts; ++i) k += ".k";
  return k;
}

bool accepted(const std::string& text) {
  vf2::config::Diagnostics d;
  return vf2::config::check_key_depth(text, "t.toml", d) && d.errors.empty();
}

}  // namespace

TEST_CASE("toml depth guard: 64 key parts pass, 65 are refused with the line", "[fuzz][config]") {
  CHECK(accepted(dotted_key(64) + " = 1\n"));
  vf2::config::Diagnostics d;
  CHECK_FALSE(vf2::config::check_key_depth("# header\n\n" + dotted_key(65) + " = 1\n", "t.toml", d));
  REQUIRE(d.errors.size() == 1);
  CHECK(d.errors[0].file == "t.toml");
  CHECK(d.errors[0].line == 3);
  CHECK(d.errors[0].message.find("64") != std::string::npos);
}

TEST_CASE("toml depth guard: table headers and quoted parts count", "[fuzz][config]") {
  CHECK_FALSE(accepted("[" + dotted_key(65) + "]\n"));
  std::string quoted = "\"a\"";
  for (int i = 0; i < 64; ++i) quoted += ".'a'";
  CHECK_FALSE(accepted(quoted + " = 1\n"));
  CHECK(accepted("\"a\".'b'.c = 1\n"));
}

TEST_CASE("toml depth guard: dots in values, strings and comments do not count", "[fuzz][config]") {
  std::string floats = "x = [";
  for (int i = 0; i < 200; ++i) floats += "1.5, ";
  floats += "2.5]\n";
  CHECK(accepted(floats));
  CHECK(accepted("x = \"" + std::string(500, '.') + "\"\n"));
  CHECK(accepted("x = '''\n" + std::string(500, '.') + "\n'''\n"));
  CHECK(accepted("x = \"\"\"\n" + std::string(500, '.') + "\\\"\"\"\"\n"));
  CHECK(accepted("# " + std::string(500, '.') + "\nx = 1\n"));
  // One dot per line over many lines: each line is its own key.
  std::string lines;
  for (int i = 0; i < 200; ++i) lines += "a" + std::to_string(i) + ".b = 1\n";
  CHECK(accepted(lines));
}

TEST_CASE("load_config refuses a 40,000-part dotted key instead of overflowing the parser's stack", "[fuzz][config]") {
  const auto r = vf2::config::load_config(dotted_key(40'000) + " = 1\n", "deep.toml");
  CHECK_FALSE(r.ok());
  REQUIRE_FALSE(r.diagnostics.errors.empty());
  CHECK(r.diagnostics.errors[0].file == "deep.toml");
}
