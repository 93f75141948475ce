#include "vf2/board/bundle.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "vf2/board/file_system.hpp"

namespace vf2::board {

namespace {

constexpr std::string_view kMagicLine = "vf2-bundle 1\n";
constexpr std::string_view kHashPrefix = "blake2b-256:";
constexpr std::string_view kPublicTag = "vf2-ed25519-public ";
constexpr std::string_view kSecretTag = "vf2-ed25519-secret ";

const unsigned char* uc(std::string_view s) { return reinterpret_cast<const unsigned char*>(s.data()); }

template <std::size_t N>
std::array<std::uint8_t, N> decode_key_text(std::string_view text, std::string_view tag, const std::string& source,
                                            const char* what) {
  const std::string expected = std::string(tag) + "<" + std::to_string(2 * N) + " hex digits>";
  if (text.substr(0, tag.size()) != tag)
    throw KeyError(source + ": not a vf2 " + what + " key file: expected \"" + expected + "\"");
  std::string_view hex = text.substr(tag.size());
  if (!hex.empty() && hex.back() == '\n') hex.remove_suffix(1);
  const auto raw = from_hex(hex);
  if (!raw || raw->size() != N)
    throw KeyError(source + ": malformed " + what + " key: expected \"" + expected + "\"");
  std::array<std::uint8_t, N> out{};
  std::memcpy(out.data(), raw->data(), N);
  return out;
}

// Writes `data` to `path` with exactly `mode`; O_EXCL so an existing file is never silently replaced.
void write_new_file(const std::string& path, std::string_view data, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) throw KeyError(path + ": cannot create: " + std::strerror(errno));
  bool ok = ::fchmod(fd, mode) == 0;  // the umask must not loosen or tighten the intended mode
  std::size_t done = 0;
  while (ok && done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  const int err = errno;
  ok = (::close(fd) == 0) && ok;
  if (!ok) {
    ::unlink(path.c_str());
    throw KeyError(path + ": write failed: " + std::strerror(err));
  }
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

}  // namespace

std::string PublicKey::id() const {
  const ContentHash h = blake2b_256(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return to_hex(h.data(), 8);
}

PublicKey SecretKey::public_key() const {
  PublicKey p;
  std::memcpy(p.bytes.data(), bytes.data() + 32, 32);
  return p;
}

KeyPair generate_keypair() {
  ensure_sodium();
  KeyPair k;
  crypto_sign_keypair(k.public_key.bytes.data(), k.secret_key.bytes.data());
  return k;
}

std::string encode_public_key(const PublicKey& k) {
  return std::string(kPublicTag) + to_hex(k.bytes.data(), k.bytes.size()) + "\n";
}
std::string encode_secret_key(const SecretKey& k) {
  return std::string(kSecretTag) + to_hex(k.bytes.data(), k.bytes.size()) + "\n";
}

PublicKey decode_public_key(std::string_view text, const std::string& source) {
  return PublicKey{decode_key_text<32>(text, kPublicTag, source, "public")};
}

SecretKey decode_secret_key(std::string_view text, const std::string& source) {
  SecretKey k{decode_key_text<64>(text, kSecretTag, source, "secret")};
  // The public half is stored inside the secret key; check it matches the seed.
  ensure_sodium();
  PublicKey derived;
  std::array<std::uint8_t, 64> sk{};
  crypto_sign_seed_keypair(derived.bytes.data(), sk.data(), k.bytes.data());
  sodium_memzero(sk.data(), sk.size());
  if (!(derived == k.public_key())) throw KeyError(source + ": secret key is inconsistent (its public half does not match its seed)");
  return k;
}

PublicKey read_public_key_file(const std::string& path) {
  PosixFileSystem fs;
  const auto text = fs.read(path);
  if (!text) throw KeyError(path + ": public key file not found");
  return decode_public_key(*text, path);
}

SecretKey read_secret_key_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw KeyError(path + ": secret key file not found");
  if ((st.st_mode & 077) != 0)
    throw KeyError(path + ": secret key file is readable by group or others (mode " +
                   std::to_string((st.st_mode >> 6) & 7) + std::to_string((st.st_mode >> 3) & 7) +
                   std::to_string(st.st_mode & 7) + "); run chmod 600 " + path);
  PosixFileSystem fs;
  auto text = fs.read(path);
  if (!text) throw KeyError(path + ": secret key file not found");
  SecretKey k = decode_secret_key(*text, path);
  sodium_memzero(text->data(), text->size());
  return k;
}

void write_keypair_files(const std::string& prefix, const KeyPair& keys, bool force) {
  const std::string pub = prefix + ".pub";
  const std::string sec = prefix + ".key";
  if (!force) {
    for (const auto& p : {pub, sec})
      if (exists(p)) throw KeyError(p + ": already exists; refusing to overwrite a key (use --force to replace it)");
    write_new_file(sec, encode_secret_key(keys.secret_key), 0600);
    try {
      write_new_file(pub, encode_public_key(keys.public_key), 0644);
    } catch (...) {
      ::unlink(sec.c_str());
      throw;
    }
    return;
  }
  // Forced: write fresh temporaries with the right modes, then rename over the old files.
  auto replace = [](const std::string& path, const std::string& text, mode_t mode) {
    const std::string tmp = path + ".tmp";
    ::unlink(tmp.c_str());
    write_new_file(tmp, text, mode);
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      ::unlink(tmp.c_str());
      throw KeyError(path + ": cannot replace: " + std::strerror(err));
    }
  };
  replace(sec, encode_secret_key(keys.secret_key), 0600);
  replace(pub, encode_public_key(keys.public_key), 0644);
  PosixFileSystem fs;
  fs.fsync_dir(parent_dir(prefix));
}

// --- bundles ---------------------------------------------------------------------------------------

std::string Bundle::canonical_bytes() const {
  std::string out(kMagicLine);
  out += "map-hash: ";
  out += map_hash ? std::string(kHashPrefix) + to_hex(*map_hash) : std::string("none");
  out += "\nconfig-bytes: " + std::to_string(config_toml.size()) + "\n";
  out += config_toml;
  out += "\n";
  return out;
}

std::string Bundle::encode() const {
  std::string out = canonical_bytes();
  out += "signature: ";
  out += signature ? "ed25519:" + signature->key_id + ":" + to_hex(signature->bytes.data(), signature->bytes.size())
                   : std::string("none");
  out += "\n";
  out += "checksum: " + std::string(kHashPrefix) + to_hex(blake2b_256(out)) + "\n";
  return out;
}

std::string Bundle::content_id() const { return to_hex(blake2b_256(canonical_bytes())); }

Bundle make_bundle(std::string config_toml, std::optional<ContentHash> map_hash, const SecretKey* key) {
  Bundle b{std::move(config_toml), map_hash, std::nullopt};
  if (key) {
    ensure_sodium();
    const std::string msg = b.canonical_bytes();
    Signature s;
    s.key_id = key->public_key().id();
    crypto_sign_detached(s.bytes.data(), nullptr, uc(msg), msg.size(), key->bytes.data());
    b.signature = s;
  }
  return b;
}

namespace {

// Reads "<key>: <value>\n" at `at`; returns the value and advances.
std::string_view field_line(std::string_view b, std::size_t& at, std::string_view key, const std::string& source) {
  const std::string prefix = std::string(key) + ": ";
  if (b.substr(at, prefix.size()) != prefix)
    throw BundleError(source, at, "expected \"" + prefix + "...\"");
  const std::size_t start = at + prefix.size();
  const std::size_t nl = b.find('\n', start);
  if (nl == std::string_view::npos) throw BundleError(source, b.size(), "the " + std::string(key) + " line has no end (truncated?)");
  at = nl + 1;
  return b.substr(start, nl - start);
}

}  // namespace

Bundle decode_bundle(std::string_view b, const std::string& source) {
  std::size_t at = 0;
  if (b.substr(0, kMagicLine.size()) != kMagicLine)
    throw BundleError(source, 0, "expected \"vf2-bundle 1\" (not a vf2 configuration bundle, or another version)");
  at = kMagicLine.size();
  Bundle out;
  const std::size_t hash_at = at + 10;
  const std::string_view map_hash = field_line(b, at, "map-hash", source);
  if (map_hash != "none") {
    if (map_hash.substr(0, kHashPrefix.size()) != kHashPrefix)
      throw BundleError(source, hash_at, "map-hash must be \"none\" or \"blake2b-256:<64 hex>\"");
    const auto h = hash_from_hex(map_hash.substr(kHashPrefix.size()));
    if (!h) throw BundleError(source, hash_at, "map-hash must be \"none\" or \"blake2b-256:<64 hex>\"");
    out.map_hash = *h;
  }
  const std::size_t size_at = at + 14;
  const std::string_view size_text = field_line(b, at, "config-bytes", source);
  std::uint64_t n = 0;
  bool size_ok = !size_text.empty() && size_text.size() <= 12 && (size_text == "0" || size_text.front() != '0');
  for (char c : size_text) size_ok = size_ok && c >= '0' && c <= '9';
  if (size_ok)
    for (char c : size_text) n = n * 10 + static_cast<std::uint64_t>(c - '0');
  if (!size_ok) throw BundleError(source, size_at, "config-bytes must be a decimal byte count");
  if (n > b.size() - at || b.size() - at - n < 1)
    throw BundleError(source, b.size(), "the configuration text is truncated: config-bytes says " + std::to_string(n) + ", " +
                                            std::to_string(b.size() - at) + " bytes follow");
  out.config_toml = std::string(b.substr(at, n));
  at += n;
  if (b[at] != '\n') throw BundleError(source, at, "expected a newline after the configuration text");
  ++at;
  const std::size_t sig_at = at + 11;
  const std::string_view sig = field_line(b, at, "signature", source);
  if (sig != "none") {
    // ed25519:<16 hex>:<128 hex>
    const bool shape = sig.size() == 8 + 16 + 1 + 128 && sig.substr(0, 8) == "ed25519:" && sig[24] == ':';
    const auto id = shape ? from_hex(sig.substr(8, 16)) : std::nullopt;
    const auto raw = shape ? from_hex(sig.substr(25)) : std::nullopt;
    if (!id || !raw) throw BundleError(source, sig_at, "signature must be \"none\" or \"ed25519:<16 hex key id>:<128 hex>\"");
    Signature s;
    s.key_id = std::string(sig.substr(8, 16));
    for (char& c : s.key_id)
      if (c >= 'A' && c <= 'F') c = static_cast<char>(c - 'A' + 'a');
    std::memcpy(s.bytes.data(), raw->data(), 64);
    out.signature = s;
  }
  const std::size_t checked_end = at;
  const std::size_t sum_at = at + 10;
  const std::string_view sum = field_line(b, at, "checksum", source);
  const auto h = sum.substr(0, kHashPrefix.size()) == kHashPrefix ? hash_from_hex(sum.substr(kHashPrefix.size())) : std::nullopt;
  if (!h) throw BundleError(source, sum_at, "checksum must be \"blake2b-256:<64 hex>\"");
  if (at != b.size()) throw BundleError(source, at, std::to_string(b.size() - at) + " unexpected bytes after the checksum line");
  const ContentHash actual = blake2b_256(b.substr(0, checked_end));
  if (actual != *h)
    throw BundleError(source, sum_at, "checksum mismatch: the bundle says " + to_hex(*h) + ", its content hashes to " +
                                          to_hex(actual) + " — corrupt or modified");
  // Canonical form: re-encoding must give the same bytes (e.g. hex case), so what was checked is what is signed.
  if (out.encode() != b) throw BundleError(source, 0, "the bundle is not in canonical form (upper-case hex?)");
  return out;
}

bool verify_signature(const Bundle& b, const PublicKey& key) {
  if (!b.signature || b.signature->key_id != key.id()) return false;
  ensure_sodium();
  const std::string msg = b.canonical_bytes();
  return crypto_sign_verify_detached(b.signature->bytes.data(), uc(msg), msg.size(), key.bytes.data()) == 0;
}

}  // namespace vf2::board
