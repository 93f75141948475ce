// WireSignal (hal/mocks): the edge log the mocks keep of what crossed their wires, from which the safety
// figures are measured (boards/sim wire_reaction.hpp). Exact values: these timestamps are the evidence.
#include <catch2/catch.hpp>

#include "vf2/mocks/wire_signal.hpp"

using vf2::mocks::WireSignal;

TEST_CASE("WireSignal: edges, the level at a time, the first edge after it", "[mocks][wire]") {
  WireSignal s;
  CHECK_FALSE(s.seen());
  CHECK(s.first_edge_to(false, 0).at == WireSignal::kNever);
  s.observe(true, 10);
  s.observe(true, 20);  // not an edge
  s.observe(true, 30);
  s.observe(false, 40);
  s.observe(false, 50);
  s.observe(true, 60);
  CHECK(s.edges() == 3);
  CHECK(s.level());
  CHECK(s.last_seen() == 60);
  bool known = false;
  CHECK(s.level_at(35, known));
  CHECK(known);
  CHECK_FALSE(s.level_at(45, known));
  CHECK(known);
  (void)s.level_at(5, known);
  CHECK_FALSE(known);  // nothing had crossed by then
  const WireSignal::Edge off = s.first_edge_to(false, 25);
  CHECK(off.at == 40);
  CHECK(off.previous_last == 30);  // the last frame that still carried "on" (e.g. the last $J before a $H)
  CHECK(s.first_edge_to(false, 41).at == WireSignal::kNever);  // no off edge after 41
  CHECK(s.first_edge_to(true, 41).at == 60);
}

TEST_CASE("WireSignal: a full ring forgets the oldest edges and says so", "[mocks][wire]") {
  WireSignal s;
  for (std::size_t i = 0; i < WireSignal::kCapacity + 10; ++i) s.observe(i % 2 == 0, static_cast<vf2::hal::Nanoseconds>(i));
  CHECK(s.edges() == WireSignal::kCapacity);
  CHECK(s.forgotten() == 10);
  bool known = true;
  (void)s.level_at(5, known);  // its edges are gone: unknown, never a guess
  CHECK_FALSE(known);
  CHECK(s.level_at(500, known) == (500 % 2 == 0));
  CHECK(known);
}
