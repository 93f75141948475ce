#include <catch2/catch.hpp>
#include "vf2/drivers/estop_can/safety_io_node.hpp"
TEST_CASE("smoke") { CHECK(true); }
