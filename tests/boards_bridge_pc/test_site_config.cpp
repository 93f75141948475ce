// What the bridge PC may run (#15 points 1 and 2): only a bundle signed by the trusted key, its map only
// through the bundle's signed hash, --config only with the explicit development override.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>

#include "simulated_disk.hpp"
#include "vf2/board/flash_store.hpp"
#include "vf2/boards/site_config.hpp"

using namespace vf2;
using namespace vf2::board;
using vf2::boards::SiteRequest;
using vf2::boards::resolve_site_config;
using vf2::boards::load_site_map;

namespace {

const std::string kStore = "/var/lib/vf2/store";

struct Bench {
  Bench() {
    char tmpl[] = "/tmp/vf2_site_test_XXXXXX";
    REQUIRE(mkdtemp(tmpl) != nullptr);
    dir = tmpl;
    write_keypair_files(dir + "/trusted", trusted, false);
    write_keypair_files(dir + "/other", other, false);
    map_a = dir + "/bridge-a.vf2map";
    map_b = dir + "/bridge-b.vf2map";
    write_map_file(map_a, {{0.5F, 0.0F, 0.2F}, {0.6F, 0.1F, 0.2F}}, MapParams{});
    write_map_file(map_b, {{0.5F, 0.0F, 0.2F}, {0.7F, 0.1F, 0.2F}}, MapParams{});  // another scan
    hash_a = read_map_file(map_a).hash;
  }
  ~Bench() { std::filesystem::remove_all(dir); }
  // Flashes a bundle onto the simulated disk under a permissive policy (what an attacker with disk
  // access, or a technician with the wrong key, could do); the daemon then checks it.
  void flash(const std::string& toml, std::optional<ContentHash> map_hash, const SecretKey* key) {
    FlashStore store(disk, kStore, SignaturePolicy{false, std::nullopt});
    REQUIRE(store.flash(make_bundle(toml, map_hash, key).encode()).ok);
  }
  SiteRequest store_request() const {
    SiteRequest r;
    r.store_dir = kStore;
    r.pubkey_path = dir + "/trusted.pub";
    return r;
  }
  std::string dir, map_a, map_b;
  ContentHash hash_a{};
  KeyPair trusted = generate_keypair(), other = generate_keypair();
  vf2::test::SimulatedDisk disk;
};

const std::string kToml = "[map]\nhash = \"\"\n";  // the TOML leaves the map unpinned

}  // namespace

TEST_CASE("Site: the signed bundle's map hash decides, even when the TOML's [map] hash is empty", "[site][map]") {
  Bench b;
  b.flash(kToml, b.hash_a, &b.trusted.secret_key);
  std::string error;
  const auto site = resolve_site_config(b.disk, b.store_request(), error);
  REQUIRE(site);
  REQUIRE(error.empty());
  REQUIRE_FALSE(site->development_override);
  config::Config cfg;  // [map] hash = "" (not pinned)
  CHECK(load_site_map(*site, cfg, b.map_a).hash == b.hash_a);
  // A swapped map (another scan of another bridge) is refused, naming both hashes.
  const ContentHash hash_b = read_map_file(b.map_b).hash;
  CHECK_THROWS_WITH(load_site_map(*site, cfg, b.map_b),
                    b.map_b + ": content hash " + to_hex(hash_b) + " differs from the configuration's map hash " +
                        to_hex(b.hash_a) + "; refusing the map");
}

TEST_CASE("Site: a TOML [map] hash that disagrees with the bundle's signed one is refused", "[site][map]") {
  Bench b;
  b.flash(kToml, b.hash_a, &b.trusted.secret_key);
  std::string error;
  const auto site = resolve_site_config(b.disk, b.store_request(), error);
  REQUIRE(site);
  config::Config cfg;
  cfg.map_file.hash = "blake2b-256:" + to_hex(blake2b_256("something else"));
  CHECK_THROWS_WITH(load_site_map(*site, cfg, b.map_a),
                    "the configuration's [map] hash " + cfg.map_file.hash +
                        " differs from the bundle's signed map hash blake2b-256:" + to_hex(b.hash_a) +
                        ": the bundle is inconsistent; re-sign it");
}

TEST_CASE("Site: a bundle that names no map cannot run", "[site][map]") {
  Bench b;
  b.flash(kToml, std::nullopt, &b.trusted.secret_key);
  std::string error;
  const auto site = resolve_site_config(b.disk, b.store_request(), error);
  REQUIRE(site);
  CHECK_THROWS_WITH(load_site_map(*site, config::Config{}, b.map_a),
                    "the configuration bundle names no map (map-hash: none); refusing " + b.map_a);
}

TEST_CASE("Site: a bundle re-signed with another key is refused, saying whose key signed it", "[site][signature]") {
  Bench b;
  b.flash(kToml, b.hash_a, &b.other.secret_key);
  std::string error;
  const auto site = resolve_site_config(b.disk, b.store_request(), error);
  REQUIRE_FALSE(site);
  CHECK(error.rfind("store " + kStore + " has no valid configuration: refusing to arm", 0) == 0);
  CHECK(error.find("signed by key " + b.other.public_key.id() + ", not by the trusted key " + b.trusted.public_key.id()) !=
        std::string::npos);
}

TEST_CASE("Site: an unsigned bundle in the store is refused", "[site][signature]") {
  Bench b;
  b.flash(kToml, b.hash_a, nullptr);
  std::string error;
  REQUIRE_FALSE(resolve_site_config(b.disk, b.store_request(), error));
  CHECK(error.rfind("store " + kStore + " has no valid configuration: refusing to arm", 0) == 0);
}

TEST_CASE("Site: --config (unsigned) is refused without the development override, and marked with it", "[site][dev]") {
  Bench b;
  const std::string path = "/etc/vf2/bench.toml";
  b.disk.write(path, kToml);
  SiteRequest r;
  r.config_file = path;
  std::string error;
  REQUIRE_FALSE(resolve_site_config(b.disk, r, error));
  CHECK(error ==
        "--config /etc/vf2/bench.toml is an unsigned configuration: refused on the bridge PC, which runs only bundles "
        "signed by the trusted key (vf2ctl sign + vf2ctl flash, then --store DIR). For a test bench without blasting add "
        "--dev-unsigned-config (the blast valve then stays disabled)");
  r.development_override = true;
  error.clear();
  const auto site = resolve_site_config(b.disk, r, error);
  REQUIRE(site);
  CHECK(site->development_override);
  CHECK_FALSE(site->bundle);
  CHECK(site->config_text == kToml);
  // Under the override a pinned TOML hash is still enforced.
  config::Config cfg;
  cfg.map_file.hash = "blake2b-256:" + to_hex(b.hash_a);
  CHECK(load_site_map(*site, cfg, b.map_a).hash == b.hash_a);
  CHECK_THROWS_WITH(load_site_map(*site, cfg, b.map_b),
                    Catch::Matchers::Contains("differs from the configuration's [map] hash " + cfg.map_file.hash));
}

TEST_CASE("Site: --config and --store together, or neither, are refused", "[site]") {
  Bench b;
  SiteRequest r = b.store_request();
  r.config_file = "/etc/vf2/bench.toml";
  std::string error;
  REQUIRE_FALSE(resolve_site_config(b.disk, r, error));
  CHECK(error == "--config and --store both given: the bridge PC runs one configuration (the store's signed bundle)");
  REQUIRE_FALSE(resolve_site_config(b.disk, SiteRequest{}, error));
  CHECK(error == "--board bridge_pc needs --store DIR (or, on a test bench, --config FILE --dev-unsigned-config)");
}
