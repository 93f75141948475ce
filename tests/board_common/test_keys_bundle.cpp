// Ed25519 key files (modes, overwrite refusal) and the bundle format.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "vf2/board/bundle.hpp"

using namespace vf2::board;

namespace {

std::string temp_dir() {
  char tmpl[] = "/tmp/vf2_keys_test_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  return tmpl;
}
unsigned mode_of(const std::string& path) {
  struct stat st {};
  REQUIRE(::stat(path.c_str(), &st) == 0);
  return st.st_mode & 0777;
}
void cleanup(const std::string& dir, const std::string& prefix) {
  ::unlink((prefix + ".pub").c_str());
  ::unlink((prefix + ".key").c_str());
  ::rmdir(dir.c_str());
}

}  // namespace

TEST_CASE("keygen writes PREFIX.pub (0644) and PREFIX.key (0600) and refuses to overwrite") {
  const std::string dir = temp_dir();
  const std::string prefix = dir + "/site";
  const mode_t old_umask = ::umask(0);  // a permissive umask must not loosen the secret key
  const KeyPair k = generate_keypair();
  write_keypair_files(prefix, k, false);
  ::umask(old_umask);
  CHECK(mode_of(prefix + ".pub") == 0644);
  CHECK(mode_of(prefix + ".key") == 0600);
  CHECK(read_public_key_file(prefix + ".pub") == k.public_key);
  CHECK(read_secret_key_file(prefix + ".key").public_key() == k.public_key);
  const KeyPair other = generate_keypair();
  CHECK_THROWS_WITH(write_keypair_files(prefix, other, false),
                    prefix + ".pub: already exists; refusing to overwrite a key (use --force to replace it)");
  CHECK(read_public_key_file(prefix + ".pub") == k.public_key);  // untouched
  write_keypair_files(prefix, other, true);
  CHECK(read_public_key_file(prefix + ".pub") == other.public_key);
  CHECK(mode_of(prefix + ".key") == 0600);
  // A secret key readable by others is refused.
  ::chmod((prefix + ".key").c_str(), 0640);
  CHECK_THROWS_WITH(read_secret_key_file(prefix + ".key"),
                    prefix + ".key: secret key file is readable by group or others (mode 640); run chmod 600 " + prefix + ".key");
  cleanup(dir, prefix);
}

TEST_CASE("key file text is strict") {
  const KeyPair k = generate_keypair();
  const std::string pub = encode_public_key(k.public_key);
  CHECK(pub.size() == 19 + 64 + 1);
  CHECK(decode_public_key(pub, "p") == k.public_key);
  CHECK_THROWS_WITH(decode_public_key("ssh-ed25519 AAAA", "p"),
                    "p: not a vf2 public key file: expected \"vf2-ed25519-public <64 hex digits>\"");
  CHECK_THROWS_WITH(decode_public_key(pub.substr(0, 50), "p"),
                    "p: malformed public key: expected \"vf2-ed25519-public <64 hex digits>\"");
  std::string sec = encode_secret_key(k.secret_key);
  CHECK(decode_secret_key(sec, "s").public_key() == k.public_key);
  sec[sec.size() - 3] = sec[sec.size() - 3] == '0' ? '1' : '0';  // corrupt the embedded public half
  CHECK_THROWS_WITH(decode_secret_key(sec, "s"), "s: secret key is inconsistent (its public half does not match its seed)");
  CHECK(k.public_key.id().size() == 16);
}

TEST_CASE("bundle layout, canonical bytes and signature") {
  const KeyPair k = generate_keypair();
  const ContentHash map = blake2b_256("map");
  const Bundle b = make_bundle("a = 1\n", map, &k.secret_key);
  const std::string canonical = b.canonical_bytes();
  CHECK(canonical == "vf2-bundle 1\nmap-hash: blake2b-256:" + to_hex(map) + "\nconfig-bytes: 6\na = 1\n\n");
  const std::string file = b.encode();
  CHECK(file.substr(0, canonical.size()) == canonical);
  const std::string sig_line = file.substr(canonical.size(), file.find('\n', canonical.size()) - canonical.size());
  CHECK(sig_line.substr(0, 11 + 8 + 16 + 1) == "signature: ed25519:" + k.public_key.id() + ":");
  CHECK(sig_line.size() == 11 + 8 + 16 + 1 + 128);
  const std::string sum_line = file.substr(file.rfind("checksum: "));
  CHECK(sum_line == "checksum: blake2b-256:" + to_hex(blake2b_256(file.substr(0, file.rfind("checksum: ")))) + "\n");
  const Bundle back = decode_bundle(file, "f");
  CHECK(back.config_toml == "a = 1\n");
  CHECK(back.map_hash == map);
  CHECK(verify_signature(back, k.public_key));
  CHECK_FALSE(verify_signature(back, generate_keypair().public_key));
  // Unsigned, no map.
  const std::string plain = make_bundle("", std::nullopt, nullptr).encode();
  const std::string plain_head = "vf2-bundle 1\nmap-hash: none\nconfig-bytes: 0\n\nsignature: none\n";
  CHECK(plain.substr(0, plain_head.size()) == plain_head);
  CHECK_FALSE(verify_signature(decode_bundle(plain, "p"), k.public_key));
  // TOML text containing the framing words does not confuse the decoder (it is length-framed).
  const std::string tricky = make_bundle("x = \"\nchecksum: blake2b-256:00\nsignature: none\"\n", std::nullopt, nullptr).encode();
  CHECK(decode_bundle(tricky, "t").config_toml == "x = \"\nchecksum: blake2b-256:00\nsignature: none\"\n");
}

TEST_CASE("bundle decoding errors name the byte") {
  const std::string good = make_bundle("a = 1\n", std::nullopt, nullptr).encode();
  auto err = [](const std::string& b) {
    try {
      (void)decode_bundle(b, "c.bundle");
    } catch (const BundleError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(err("") == "c.bundle: byte 0: expected \"vf2-bundle 1\" (not a vf2 configuration bundle, or another version)");
  std::string b = good;
  b.replace(b.find("config-bytes: 6"), 15, "config-bytes: 9");
  // 13 + 15 + 16 = 44 header bytes, then 9 bytes of "text", and byte 53 is not the newline.
  CHECK(err(b) == "c.bundle: byte 53: expected a newline after the configuration text");
  b = good;
  b.replace(b.find("config-bytes: 6"), 15, "config-bytes: 999");
  CHECK(b.size() == 156);
  CHECK(err(b) == "c.bundle: byte 156: the configuration text is truncated: config-bytes says 999, 110 bytes follow");
  b = good;
  b.replace(b.find("config-bytes: 6"), 15, "config-bytes: 06");
  CHECK(err(b) == "c.bundle: byte 42: config-bytes must be a decimal byte count");
  CHECK_THAT(err(good + "x"), Catch::Contains("1 unexpected bytes after the checksum line"));
  b = good;
  b[b.size() - 2] = b[b.size() - 2] == 'a' ? 'b' : 'a';
  CHECK_THAT(err(b), Catch::Contains("checksum mismatch"));
}
