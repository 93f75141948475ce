// The codec and the link's hot path never allocate: counted by the executable's replaced global
// operator new (vf2/testing/allocation_counter.hpp, counting only inside the measured window). Runs in
// every build, the sanitizer ones included (the shared counter replaces every form of new and delete).
#include <catch2/catch.hpp>

#include "rig.hpp"
#include "vf2/testing/allocation_counter.hpp"

using namespace denso_test;
using vf2::testing::ProcessAllocationWindow;
namespace line = vf2::hal::line;

TEST_CASE("parse and format of every frame type allocate nothing") {
  const char* frames[] = {"$J,00001,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000*56\r", "$Q,00001*4C\r",
                          "$S,00007,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000,0005*60\r",
                          "$E,00003,84204051*78\r", "$V,00002,025*53\r", "$Q,00001*4D\r", "garbage\r"};
  ProcessAllocationWindow window;
  std::size_t ok = 0;
  for (int round = 0; round < 1000; ++round) {
    for (const char* f : frames) {
      const line::ParseResult r = line::parse_frame(std::string_view(f));
      if (r.ok()) {
        line::FrameBuffer b{};
        ok += line::format_frame(b, r.frame) > 0 ? 1u : 0u;
      }
    }
  }
  const std::uint64_t allocations = window.close();
  CHECK(ok == 5 * 1000);
  CHECK(allocations == 0);
}

TEST_CASE("DensoLink::poll and MockDenso::step allocate nothing after construction") {
  Rig rig(link_config(115'200, vf2::config::RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.activate(0) == vf2::hal::LinkResult::Ok);
  rig.run_for(10 * kMs);
  ProcessAllocationWindow window;
  rig.run_until(rig.now + vf2::hal::kNsPerSec, 10 * kUs, [&] {
    (void)rig.link.set_target({0.1 * static_cast<double>(rig.now) * 1e-9, 0, 0, 0, 0, 0});
  });
  rig.mock.drop_next_replies(1);
  rig.mock.corrupt_next_replies(1);
  rig.run_for(200 * kMs);
  const std::uint64_t allocations = window.close();
  CHECK(rig.link.feedback().count > 50);
  CHECK(allocations == 0);
}

