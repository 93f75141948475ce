// The codec and the link's hot path never allocate: counted by replacing the global operator new for
// this test executable (counting only inside the measured region). Sanitizer builds keep their own
// allocator (a replaced operator new confuses their bookkeeping), so these cases run in the normal builds.
#include <catch2/catch.hpp>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define VF2_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define VF2_SANITIZED 1
#endif
#endif

#ifndef VF2_SANITIZED

#include <atomic>
#include <cstdlib>
#include <new>

#include "rig.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace denso_test;
namespace line = vf2::hal::line;

TEST_CASE("parse and format of every frame type allocate nothing") {
  const char* frames[] = {"$J,00001,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000*56\r", "$Q,00001*4C\r",
                          "$S,00007,+010.000,-020.500,+090.000,+000.000,-045.125,+180.000,0005*60\r",
                          "$E,00003,84204051*78\r", "$V,00002,025*53\r", "$Q,00001*4D\r", "garbage\r"};
  g_allocations = 0;
  g_counting = true;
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
  g_counting = false;
  CHECK(ok == 5 * 1000);
  CHECK(g_allocations == 0);
}

TEST_CASE("DensoLink::poll and MockDenso::step allocate nothing after construction") {
  Rig rig(link_config(115'200, vf2::config::RobotLinkMode::ClosedLoop, 0.001), mock_config(115'200));
  REQUIRE(rig.link.activate(0) == vf2::hal::LinkResult::Ok);
  rig.run_for(10 * kMs);
  g_allocations = 0;
  g_counting = true;
  rig.run_until(rig.now + vf2::hal::kNsPerSec, 10 * kUs, [&] {
    (void)rig.link.set_target({0.1 * static_cast<double>(rig.now) * 1e-9, 0, 0, 0, 0, 0});
  });
  rig.mock.drop_next_replies(1);
  rig.mock.corrupt_next_replies(1);
  rig.run_for(200 * kMs);
  g_counting = false;
  CHECK(rig.link.feedback().count > 50);
  CHECK(g_allocations == 0);
}

#endif  // VF2_SANITIZED
