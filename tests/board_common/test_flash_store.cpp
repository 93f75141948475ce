// The A/B flash store: atomic flash under power cuts at every step, tampering, signature policies,
// rollback, fallback to the last-known-good, refusal to arm.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <set>

#include "simulated_disk.hpp"
#include "vf2/board/flash_store.hpp"

using namespace vf2::board;
using vf2::test::PowerCut;
using vf2::test::SimulatedDisk;

namespace {

const std::string kDir = "/var/lib/vf2/store";

const KeyPair& test_keys() {
  static const KeyPair k = generate_keypair();
  return k;
}

SignaturePolicy require_policy() { return SignaturePolicy{true, test_keys().public_key}; }
SignaturePolicy warn_policy() { return SignaturePolicy{false, test_keys().public_key}; }

std::string config_text(int version) {
  return "# test configuration\n[board]\nname = \"bridge_pc\"\nrevision = " + std::to_string(version) + "\n";
}

std::string signed_bundle(int version) {
  return make_bundle(config_text(version), blake2b_256("map " + std::to_string(version)), &test_keys().secret_key).encode();
}

// Which configuration the store yields after a (re)boot: its revision, 0 when it refuses to arm.
int yielded(FlashStore& store) {
  const LoadReport r = store.load_active();
  if (!r.armable()) return 0;
  const auto at = r.bundle->config_toml.find("revision = ");
  return std::stoi(r.bundle->config_toml.substr(at + 11));
}

constexpr SimulatedDisk::Entries kEntries[] = {SimulatedDisk::Entries::Visible, SimulatedDisk::Entries::Durable};
constexpr SimulatedDisk::Content kContents[] = {SimulatedDisk::Content::Visible, SimulatedDisk::Content::Durable};

// Cuts the power at every step of flashing `next` onto `disk` (already holding `before`), reboots into
// each of the four survivor states, and checks the store yields `before` or `next` and nothing else.
void power_cut_everywhere(const SimulatedDisk& prepared, int before, int next) {
  // Dry run: how many steps a complete flash takes.
  SimulatedDisk dry = prepared;
  {
    FlashStore store(dry, kDir, require_policy());
    const StoreResult r = store.flash(signed_bundle(next));
    REQUIRE(r.ok);
    REQUIRE(yielded(store) == next);
  }
  const int steps = dry.steps() - prepared.steps();
  REQUIRE(steps == 8);  // 2 × (write tmp, fsync, rename, fsync dir): the slot, then the record
  int saw_old = 0, saw_new = 0;
  for (int cut = 0; cut < steps; ++cut) {
    SimulatedDisk disk = prepared;
    disk.cut_before(prepared.steps() + cut);
    {
      FlashStore store(disk, kDir, require_policy());
      try {
        const StoreResult r = store.flash(signed_bundle(next));
        CHECK_FALSE(r.ok);
      } catch (const PowerCut&) {
      }
    }
    REQUIRE(disk.cut());
    for (auto e : kEntries)
      for (auto c : kContents) {
        SimulatedDisk rebooted = disk.reboot(e, c);
        FlashStore store(rebooted, kDir, require_policy());
        const int got = yielded(store);
        INFO("cut before step " << cut << ", entries " << (e == kEntries[0] ? "visible" : "durable") << ", content "
                                << (c == kContents[0] ? "visible" : "durable"));
        CHECK((got == before || got == next));
        if (got == before) ++saw_old;
        if (got == next) ++saw_new;
        if (before != 0 && got == before) CHECK_FALSE(store.load_active().fell_back);
        // The store stays usable: flashing again after the reboot succeeds and yields the new config.
        const StoreResult again = store.flash(signed_bundle(next));
        CHECK(again.ok);
        CHECK(yielded(store) == next);
      }
  }
  // Both outcomes occur across the cut points: the test really exercises the commit point.
  CHECK(saw_old > 0);
  CHECK(saw_new > 0);
}

}  // namespace

TEST_CASE("power cut at every step of the first flash yields nothing or the new configuration") {
  power_cut_everywhere(SimulatedDisk{}, 0, 1);
}

TEST_CASE("power cut at every step of a flash over two full slots yields the old or the new configuration") {
  SimulatedDisk disk;
  {
    FlashStore store(disk, kDir, require_policy());
    REQUIRE(store.flash(signed_bundle(1)).ok);  // slot A
    REQUIRE(store.flash(signed_bundle(2)).ok);  // slot B, A is last-known-good
    REQUIRE(yielded(store) == 2);
  }
  disk.sync_all();
  power_cut_everywhere(disk, 2, 3);  // writes slot A (holding 1)
}

TEST_CASE("the simulated disk catches a non-atomic write (the power-cut test has teeth)") {
  // Writing the record in place (no temporary file, no rename) can leave a torn record.
  SimulatedDisk disk;
  {
    FlashStore store(disk, kDir, require_policy());
    REQUIRE(store.flash(signed_bundle(1)).ok);
  }
  disk.sync_all();
  SimulatedDisk naive = disk;
  naive.cut_before(naive.steps());
  try {
    naive.write(kDir + "/active", encode_record(ActiveRecord{Slot::B, 2, "naive"}));
  } catch (const PowerCut&) {
  }
  SimulatedDisk rebooted = naive.reboot(SimulatedDisk::Entries::Visible, SimulatedDisk::Content::Visible);
  FlashStore store(rebooted, kDir, require_policy());
  CHECK(yielded(store) == 0);  // neither old nor new: exactly what write_file_atomically prevents
  CHECK_THAT(store.load_active().errors.at(0), Catch::Contains("the active-slot record is unreadable"));
}

TEST_CASE("flash writes the inactive slot and keeps the previous one as last-known-good") {
  SimulatedDisk disk;
  FlashStore store(disk, kDir, require_policy());
  StoreResult r = store.flash(signed_bundle(1), "technician J. Doe");
  REQUIRE(r.ok);
  CHECK(r.active == Slot::A);
  CHECK(r.generation == 1);
  CHECK(r.message == "slot A is now active (generation 1)");
  r = store.flash(signed_bundle(2));
  REQUIRE(r.ok);
  CHECK(r.active == Slot::B);
  CHECK(r.message == "slot B is now active (generation 2); slot A kept as last-known-good");
  const StoreStatus s = store.status();
  REQUIRE(s.record);
  CHECK(s.record->active == Slot::B);
  CHECK(s.record->generation == 2);
  CHECK_THAT(s.record->reason, Catch::StartsWith("flashed bundle ") && Catch::Contains("signed by " + test_keys().public_key.id()));
  CHECK(s.slots[0].check.ok());
  CHECK(s.slots[1].check.ok());
  CHECK(s.load.slot == Slot::B);
  CHECK_THAT(s.load.summary, Catch::StartsWith("slot B active (generation 2): flashed bundle "));
  // The note lands in the record's reason, on one line.
  FlashStore store2(disk, kDir, require_policy());
  REQUIRE(store2.flash(signed_bundle(3), "by\nJ. Doe").ok);
  CHECK_THAT(store2.status().record->reason, Catch::EndsWith("; by J. Doe"));
  // No temporary files remain.
  CHECK_FALSE(disk.has(kDir + "/active.tmp"));
  CHECK_FALSE(disk.has(kDir + "/slot-A.bundle.tmp"));
}

TEST_CASE("an invalid bundle never touches the store") {
  SimulatedDisk disk;
  FlashStore store(disk, kDir, require_policy());
  REQUIRE(store.flash(signed_bundle(1)).ok);
  const int steps = disk.steps();
  SECTION("bad TOML") {
    const std::string b = make_bundle("[board\nname = 1\n", std::nullopt, &test_keys().secret_key).encode();
    const StoreResult r = store.flash(b);
    CHECK_FALSE(r.ok);
    REQUIRE(r.errors.size() == 1);
    CHECK_THAT(r.errors[0], Catch::StartsWith("bundle:1:") && Catch::Contains("TOML syntax error"));
  }
  SECTION("validator error") {
    FlashStore validating(disk, kDir, require_policy(), [](const toml::table& t, const Bundle&, vf2::config::Diagnostics& d) {
      if (!t.contains("robot")) d.errors.push_back({"bundle", 0, "robot", "", "the [robot] section is required"});
    });
    const StoreResult r = validating.flash(signed_bundle(2));
    CHECK_FALSE(r.ok);
    REQUIRE(r.errors.size() == 1);
    CHECK_THAT(r.errors[0], Catch::Contains("the [robot] section is required"));
    CHECK(r.message == "flash refused: the bundle is invalid; the store is unchanged");
  }
  SECTION("garbage") {
    const StoreResult r = store.flash("hello");
    CHECK_FALSE(r.ok);
    CHECK(r.errors.at(0) == "bundle: byte 0: expected \"vf2-bundle 1\" (not a vf2 configuration bundle, or another version)");
  }
  CHECK(disk.steps() == steps);  // not a single write
  CHECK(yielded(store) == 1);
}

TEST_CASE("a tampered byte anywhere in a bundle is rejected") {
  const std::string good = signed_bundle(7);
  REQUIRE(check_bundle(good, "b", require_policy(), {}).ok());
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (const unsigned flip : {0x01u, 0x80u}) {
      std::string bad = good;
      bad[i] = static_cast<char>(static_cast<unsigned>(static_cast<unsigned char>(bad[i])) ^ flip);
      INFO("byte " << i << " xor " << int(flip));
      CHECK_FALSE(check_bundle(bad, "b", require_policy(), {}).ok());
      CHECK_FALSE(check_bundle(bad, "b", warn_policy(), {}).ok());  // the checksum is never optional
    }
  }
  // Truncation at every length is rejected too.
  for (std::size_t n = 0; n < good.size(); ++n) CHECK_FALSE(check_bundle(good.substr(0, n), "b", warn_policy(), {}).ok());
  CHECK_FALSE(check_bundle(good + "\n", "b", warn_policy(), {}).ok());
}

TEST_CASE("a tampered byte with a recomputed checksum is caught by the signature") {
  const Bundle original = decode_bundle(signed_bundle(7), "b");
  const std::string canonical = original.canonical_bytes();
  const std::size_t toml_at = canonical.find("# test");
  for (std::size_t i = toml_at; i < toml_at + original.config_toml.size(); ++i) {
    Bundle forged = original;
    forged.config_toml[i - toml_at] = static_cast<char>(forged.config_toml[i - toml_at] ^ 0x04);
    const std::string bytes = forged.encode();  // consistent framing and checksum, stale signature
    INFO("config byte " << i - toml_at);
    const BundleCheck strict = check_bundle(bytes, "b", require_policy(), {});
    CHECK_FALSE(strict.ok());
    CHECK_THAT(strict.errors.at(0), Catch::Contains("the Ed25519 signature does not verify"));
  }
  // The map hash is signed too.
  Bundle forged = original;
  forged.map_hash = blake2b_256("another map");
  CHECK_FALSE(check_bundle(forged.encode(), "b", require_policy(), {}).ok());
}

TEST_CASE("a tampered slot on disk falls back to the last-known-good, at every byte") {
  SimulatedDisk disk;
  {
    FlashStore store(disk, kDir, require_policy());
    REQUIRE(store.flash(signed_bundle(1)).ok);
    REQUIRE(store.flash(signed_bundle(2)).ok);
  }
  const std::string slot_b = disk.file(kDir + "/slot-B.bundle");
  for (std::size_t i = 0; i < slot_b.size(); ++i) {
    SimulatedDisk d = disk;
    std::string& f = d.file(kDir + "/slot-B.bundle");
    f[i] = static_cast<char>(f[i] ^ 0x20);
    FlashStore store(d, kDir, require_policy());
    const LoadReport r = store.load_active();
    INFO("byte " << i);
    REQUIRE(r.armable());
    CHECK(r.fell_back);
    CHECK(r.slot == Slot::A);
    CHECK(yielded(store) == 1);
    CHECK_THAT(r.summary, Catch::StartsWith("ACTIVE SLOT B IS INVALID — FALLING BACK TO LAST-KNOWN-GOOD SLOT A"));
    CHECK_THAT(r.errors.at(0), Catch::StartsWith("active slot B: "));
  }
}

TEST_CASE("signature policy: bridge_pc refuses, sim warns") {
  const std::string unsigned_bundle = make_bundle(config_text(1), std::nullopt, nullptr).encode();
  const KeyPair stranger = generate_keypair();
  const std::string foreign = make_bundle(config_text(1), std::nullopt, &stranger.secret_key).encode();

  SECTION("unsigned") {
    const BundleCheck strict = check_bundle(unsigned_bundle, "c.bundle", require_policy(), {});
    CHECK_FALSE(strict.ok());
    CHECK(strict.errors == std::vector<std::string>{"c.bundle: the bundle is not signed"});
    const BundleCheck lax = check_bundle(unsigned_bundle, "c.bundle", warn_policy(), {});
    CHECK(lax.ok());
    CHECK(lax.warnings ==
          std::vector<std::string>{"c.bundle: the bundle is not signed (accepted: this board does not require signatures)"});
  }
  SECTION("signed by another key") {
    const BundleCheck strict = check_bundle(foreign, "c.bundle", require_policy(), {});
    CHECK(strict.errors == std::vector<std::string>{"c.bundle: signed by key " + stranger.public_key.id() +
                                                    ", not by the trusted key " + test_keys().public_key.id()});
    CHECK(check_bundle(foreign, "c.bundle", warn_policy(), {}).ok());
  }
  SECTION("no trusted key configured") {
    const BundleCheck strict = check_bundle(signed_bundle(1), "c.bundle", SignaturePolicy{true, std::nullopt}, {});
    CHECK(strict.errors == std::vector<std::string>{"c.bundle: signed by key " + test_keys().public_key.id() +
                                                    ", but no trusted public key is configured to verify it"});
  }
  SECTION("the store applies the policy at flash and at load") {
    SimulatedDisk disk;
    FlashStore sim(disk, kDir, warn_policy());
    const StoreResult r = sim.flash(unsigned_bundle);
    CHECK(r.ok);
    CHECK(r.warnings.size() == 1);
    CHECK(sim.load_active().armable());
    CHECK(sim.load_active().warnings.size() == 1);
    FlashStore bridge(disk, kDir, require_policy());
    CHECK_FALSE(bridge.load_active().armable());  // the same store refuses to arm under bridge_pc's policy
    CHECK_FALSE(bridge.flash(unsigned_bundle).ok);
  }
}

TEST_CASE("rollback returns to the last-known-good once, a second one has nothing older to go to") {
  SimulatedDisk disk;
  FlashStore store(disk, kDir, require_policy());
  SECTION("nothing flashed") {
    const StoreResult r = store.rollback();
    CHECK_FALSE(r.ok);
    CHECK(r.errors == std::vector<std::string>{"nothing to roll back: no configuration has been flashed into " + kDir});
  }
  SECTION("only one slot") {
    REQUIRE(store.flash(signed_bundle(1)).ok);
    const StoreResult r = store.rollback();
    CHECK_FALSE(r.ok);
    CHECK(r.message == "rollback refused: the last-known-good slot B is not valid; slot A stays active");
    CHECK(yielded(store) == 1);
  }
  SECTION("two slots") {
    REQUIRE(store.flash(signed_bundle(1)).ok);
    REQUIRE(store.flash(signed_bundle(2)).ok);
    StoreResult r = store.rollback();
    REQUIRE(r.ok);
    CHECK(r.active == Slot::A);
    CHECK(r.generation == 3);
    CHECK(r.message == "slot A is active again (generation 3); slot B is now the last-known-good");
    CHECK(yielded(store) == 1);
    CHECK_THAT(store.status().record->reason, Catch::StartsWith("rolled back from slot B to bundle "));
    // A second rollback would undo the first (slot B holds the newer bundle): refused, nothing changes.
    r = store.rollback();
    CHECK_FALSE(r.ok);
    CHECK(r.message == "rollback refused: nothing older to roll back to; slot A stays active");
    CHECK(r.errors == std::vector<std::string>{
                          "nothing older to roll back to: slot A is active since a rollback (generation 3), and slot B "
                          "holds the newer configuration it replaced; to use that one again, flash its bundle"});
    CHECK(store.status().record->generation == 3);
    CHECK(yielded(store) == 1);
    // The next flash replaces the slot that is not active, and makes a rollback possible again.
    REQUIRE(store.flash(signed_bundle(3)).ok);
    CHECK(store.status().record->active == Slot::B);
    CHECK(yielded(store) == 3);
    r = store.rollback();
    REQUIRE(r.ok);
    CHECK(yielded(store) == 1);
  }
  SECTION("a tampered last-known-good is not rolled back to") {
    REQUIRE(store.flash(signed_bundle(1)).ok);
    REQUIRE(store.flash(signed_bundle(2)).ok);
    disk.file(kDir + "/slot-A.bundle")[40] ^= 1;
    CHECK_FALSE(store.rollback().ok);
    CHECK(yielded(store) == 2);
  }
}

TEST_CASE("neither slot valid, or no readable record: refuse to arm") {
  SimulatedDisk disk;
  FlashStore store(disk, kDir, require_policy());
  SECTION("empty store") {
    const LoadReport r = store.load_active();
    CHECK_FALSE(r.armable());
    CHECK(r.summary == "REFUSING TO ARM: no configuration has been flashed into " + kDir);
  }
  SECTION("both slots corrupt") {
    REQUIRE(store.flash(signed_bundle(1)).ok);
    REQUIRE(store.flash(signed_bundle(2)).ok);
    disk.file(kDir + "/slot-A.bundle")[3] ^= 1;
    disk.file(kDir + "/slot-B.bundle").resize(10);
    const LoadReport r = store.load_active();
    CHECK_FALSE(r.armable());
    CHECK(r.summary == "REFUSING TO ARM: neither slot A nor slot B holds a valid configuration");
    REQUIRE(r.errors.size() == 2);
    CHECK_THAT(r.errors[0], Catch::StartsWith("active slot B: "));
    CHECK_THAT(r.errors[1], Catch::StartsWith("last-known-good slot A: "));
  }
  SECTION("active slot valid but the last-known-good missing, then the active corrupt") {
    REQUIRE(store.flash(signed_bundle(1)).ok);
    disk.file(kDir + "/slot-A.bundle")[20] ^= 1;
    const LoadReport r = store.load_active();
    CHECK_FALSE(r.armable());
    CHECK_THAT(r.errors.at(1), Catch::StartsWith("last-known-good slot B: slot B is empty"));
  }
  SECTION("corrupt record") {
    REQUIRE(store.flash(signed_bundle(1)).ok);
    disk.file(kDir + "/active")[22] ^= 1;
    const LoadReport r = store.load_active();
    CHECK_FALSE(r.armable());
    CHECK(r.summary == "REFUSING TO ARM: the active-slot record is unreadable; re-flash a configuration (vf2ctl flash)");
    // Re-flashing recovers, and keeps the good slot A.
    const StoreResult f = store.flash(signed_bundle(2));
    REQUIRE(f.ok);
    CHECK(f.active == Slot::B);
    CHECK(yielded(store) == 2);
  }
}

TEST_CASE("flashing while running on the last-known-good replaces the invalid slot, not the good one") {
  SimulatedDisk disk;
  FlashStore store(disk, kDir, require_policy());
  REQUIRE(store.flash(signed_bundle(1)).ok);  // A
  REQUIRE(store.flash(signed_bundle(2)).ok);  // B
  disk.file(kDir + "/slot-B.bundle")[30] ^= 1;
  REQUIRE(store.load_active().fell_back);
  const StoreResult r = store.flash(signed_bundle(3));
  REQUIRE(r.ok);
  CHECK(r.active == Slot::B);
  CHECK(yielded(store) == 3);
  REQUIRE(store.rollback().ok);
  CHECK(yielded(store) == 1);  // the good slot survived
}

TEST_CASE("the active record round-trips and rejects every malformation") {
  const ActiveRecord r{Slot::B, 42, "flashed bundle abc"};
  const std::string bytes = encode_record(r);
  const std::string head = "vf2-store-record 1\nactive: B\ngeneration: 42\nreason: flashed bundle abc\nchecksum: blake2b-256:";
  CHECK(bytes.substr(0, head.size()) == head);
  const ActiveRecord back = decode_record(bytes, "active");
  CHECK(back.active == Slot::B);
  CHECK(back.generation == 42);
  CHECK(back.reason == "flashed bundle abc");
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x01);
    CHECK_THROWS_AS(decode_record(bad, "active"), BundleError);
  }
}

TEST_CASE("the real file system: flash, status, rollback in a temporary directory") {
  char tmpl[] = "/tmp/vf2_store_test_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const std::string dir = std::string(tmpl) + "/store";
  PosixFileSystem fs;
  FlashStore store(fs, dir, require_policy());
  REQUIRE(store.flash(signed_bundle(1)).ok);
  REQUIRE(store.flash(signed_bundle(2)).ok);
  CHECK(yielded(store) == 2);
  REQUIRE(store.rollback().ok);
  FlashStore after_reboot(fs, dir, require_policy());
  CHECK(yielded(after_reboot) == 1);
  CHECK(fs.read(dir + "/active.tmp") == std::nullopt);
  for (const char* f : {"/slot-A.bundle", "/slot-B.bundle", "/active"}) fs.remove(dir + f);
  ::rmdir(dir.c_str());
  ::rmdir(tmpl);
}

TEST_CASE("the daemon refuses a map whose hash differs from the configuration's") {
  char tmpl[] = "/tmp/vf2_mapcheck_test_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const std::string path = std::string(tmpl) + "/scene.vf2map";
  const std::vector<vf2::MapPoint> points = {{0, 0, 0}, {1, 2, 3}};
  write_map_file(path, points, MapParams{});
  const ContentHash h = read_map_file(path).hash;
  const Bundle right = make_bundle("a = 1\n", h, nullptr);
  CHECK(load_map_for(right, path).points == points);
  const Bundle wrong = make_bundle("a = 1\n", blake2b_256("other"), nullptr);
  CHECK_THROWS_WITH(load_map_for(wrong, path), path + ": content hash " + to_hex(h) +
                                                   " differs from the configuration's map hash " +
                                                   to_hex(blake2b_256("other")) + "; refusing the map");
  const Bundle none = make_bundle("a = 1\n", std::nullopt, nullptr);
  CHECK_THROWS_WITH(load_map_for(none, path),
                    "the configuration bundle names no map (map-hash: none); refusing " + path);
  std::remove(path.c_str());
  ::rmdir(tmpl);
}

namespace {

// Cuts the power before every step of `op` on a copy of `prepared`, reboots into the four survivor states
// and collects what the store yields. Returns the set of yielded revisions.
std::set<int> yields_after_cuts(const SimulatedDisk& prepared, const std::function<void(FlashStore&)>& op, int expected_steps) {
  SimulatedDisk dry = prepared;
  {
    FlashStore store(dry, kDir, require_policy());
    op(store);
  }
  REQUIRE(dry.steps() - prepared.steps() == expected_steps);
  std::set<int> seen;
  for (int cut = 0; cut < expected_steps; ++cut) {
    SimulatedDisk disk = prepared;
    disk.cut_before(prepared.steps() + cut);
    {
      FlashStore store(disk, kDir, require_policy());
      try {
        op(store);
      } catch (const PowerCut&) {
      }
    }
    for (auto e : kEntries)
      for (auto c : kContents) {
        SimulatedDisk rebooted = disk.reboot(e, c);
        FlashStore store(rebooted, kDir, require_policy());
        seen.insert(yielded(store));
      }
  }
  return seen;
}

}  // namespace

TEST_CASE("power cut at every step of a rollback yields the rolled-from or the rolled-to configuration") {
  SimulatedDisk disk;
  {
    FlashStore store(disk, kDir, require_policy());
    REQUIRE(store.flash(signed_bundle(1)).ok);
    REQUIRE(store.flash(signed_bundle(2)).ok);
  }
  disk.sync_all();
  const auto seen = yields_after_cuts(disk, [](FlashStore& s) { (void)s.rollback(); }, 4);
  CHECK(seen == std::set<int>{1, 2});
}

TEST_CASE("power cut at every step of a flash that replaces an invalid active slot yields the last-known-good or the new") {
  SimulatedDisk disk;
  {
    FlashStore store(disk, kDir, require_policy());
    REQUIRE(store.flash(signed_bundle(1)).ok);  // A
    REQUIRE(store.flash(signed_bundle(2)).ok);  // B, active
  }
  disk.file(kDir + "/slot-B.bundle")[30] ^= 1;  // B rots: the daemon runs on A
  disk.sync_all();
  const auto seen = yields_after_cuts(disk, [](FlashStore& s) { (void)s.flash(signed_bundle(3)); }, 8);
  CHECK(seen == std::set<int>{1, 3});
}
