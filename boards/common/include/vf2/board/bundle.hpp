#pragma once
// Configuration bundles and their Ed25519 signatures (libsodium).
//
// A bundle is what gets flashed: the configuration's TOML text, the hash of the map it names, an
// optional signature and a checksum. File layout (text framing, byte-exact):
//
//   vf2-bundle 1\n
//   map-hash: blake2b-256:<64 hex>\n        or   map-hash: none\n
//   config-bytes: <N>\n
//   <N bytes: the TOML text, verbatim>\n
//   signature: ed25519:<16 hex key id>:<128 hex>\n   or   signature: none\n
//   checksum: blake2b-256:<64 hex>\n
//
// The canonical bytes — what the signature signs — are everything up to and including the "\n" after
// the TOML text. The checksum is BLAKE2b-256 of everything before the "checksum:" line (so it also
// covers the signature line). Nothing may follow the checksum line. Any change to any byte is caught:
// by the framing, by the checksum, and — for someone who recomputes the checksum — by the signature.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "vf2/board/content_hash.hpp"

namespace vf2::board {

class KeyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class BundleError : public std::runtime_error {
 public:
  BundleError(const std::string& source, std::size_t offset, const std::string& what)
      : std::runtime_error(source + ": byte " + std::to_string(offset) + ": " + what), offset_(offset) {}
  [[nodiscard]] std::size_t offset() const { return offset_; }
 private:
  std::size_t offset_;
};

struct PublicKey {
  std::array<std::uint8_t, 32> bytes{};
  // First 8 bytes of BLAKE2b-256(public key), hex: names the key in bundles and messages.
  [[nodiscard]] std::string id() const;
  bool operator==(const PublicKey&) const = default;
};
struct SecretKey {
  std::array<std::uint8_t, 64> bytes{};  // libsodium layout: seed ‖ public key
  [[nodiscard]] PublicKey public_key() const;
};
struct KeyPair {
  PublicKey public_key;
  SecretKey secret_key;
};

[[nodiscard]] KeyPair generate_keypair();  // crypto_sign_keypair

// Key files: PREFIX.pub = "vf2-ed25519-public <64 hex>\n", PREFIX.key = "vf2-ed25519-secret <128 hex>\n".
[[nodiscard]] std::string encode_public_key(const PublicKey& k);
[[nodiscard]] std::string encode_secret_key(const SecretKey& k);
[[nodiscard]] PublicKey decode_public_key(std::string_view text, const std::string& source);   // throws KeyError
[[nodiscard]] SecretKey decode_secret_key(std::string_view text, const std::string& source);   // throws KeyError
[[nodiscard]] PublicKey read_public_key_file(const std::string& path);
[[nodiscard]] SecretKey read_secret_key_file(const std::string& path);  // also refuses a group/world-readable file
// Writes PREFIX.pub (mode 0644) and PREFIX.key (mode 0600). Refuses (KeyError, nothing written) when either
// exists unless `force`; with `force`, each file is replaced atomically.
void write_keypair_files(const std::string& prefix, const KeyPair& keys, bool force);

struct Signature {
  std::string key_id;  // PublicKey::id() of the signer
  std::array<std::uint8_t, 64> bytes{};
};

struct Bundle {
  std::string config_toml;
  std::optional<ContentHash> map_hash;
  std::optional<Signature> signature;

  [[nodiscard]] std::string canonical_bytes() const;  // what is signed
  [[nodiscard]] std::string encode() const;           // the whole file, with signature and checksum lines
  // Identifies the bundle in status output: BLAKE2b-256 of the canonical bytes, hex.
  [[nodiscard]] std::string content_id() const;
};

// Builds a bundle; signs it when `key` is given.
[[nodiscard]] Bundle make_bundle(std::string config_toml, std::optional<ContentHash> map_hash, const SecretKey* key);
// Strict decoding of the framing and the checksum (not the signature: see verify_signature).
[[nodiscard]] Bundle decode_bundle(std::string_view bytes, const std::string& source);
// True when the bundle carries a signature by `key` that verifies over its canonical bytes.
[[nodiscard]] bool verify_signature(const Bundle& b, const PublicKey& key);

}  // namespace vf2::board
