#include <catch2/catch.hpp>
#include "vf2/hal/falcon_protocol.hpp"
TEST_CASE("placeholder compile") { REQUIRE(true); }
