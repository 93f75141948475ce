#pragma once
// Fuzz entry: the flash store reader (boards/common flash_store.hpp, bundle.hpp).
//
// Input: byte 0 = mode, then u16 LE length + slot-A bytes, u16 LE length + slot-B bytes, the rest = the
// active-slot record. Mode bit 0: recompute the checksum line of both slots, bit 1: of the record (so the
// fuzzer reaches the checks behind the checksums); bit 2: require signatures (the bridge_pc policy; a fixed
// trusted key), else the sim policy.
//  * decode_bundle / decode_record / decode_public_key fail only with their documented exceptions; an
//    accepted bundle or record encodes back to bytes that decode to the same content.
//  * check_bundle never throws (problems are errors in its result), with the configuration validator
//    (load_config) wired in as the lead does.
//  * FlashStore::load_active / status on an in-memory disk holding the three files never throw and never
//    write; an armable result comes from a slot whose own check is ok.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "vf2/board/bundle.hpp"
#include "vf2/board/content_hash.hpp"
#include "vf2/board/file_system.hpp"
#include "vf2/board/flash_store.hpp"
#include "vf2/config/config.hpp"
#include "vf2/fuzz/check.hpp"

namespace vf2::fuzz {

// A disk in memory; counts writes so that "load never writes" can be checked.
class MemoryFileSystem final : public board::FileSystem {
 public:
  std::map<std::string, std::string> files;
  std::size_t mutations = 0;
  std::optional<std::string> read(const std::string& path) override {
    const auto it = files.find(path);
    if (it == files.end()) return std::nullopt;
    return it->second;
  }
  void write(const std::string& path, std::string_view data) override { ++mutations; files[path] = std::string(data); }
  void fsync(const std::string&) override {}
  void rename(const std::string& from, const std::string& to) override {
    ++mutations;
    const auto it = files.find(from);
    if (it == files.end()) throw board::FileSystemError("rename: no such file " + from);
    files[to] = it->second;
    files.erase(from);
  }
  void fsync_dir(const std::string&) override {}
  void remove(const std::string& path) override { ++mutations; files.erase(path); }
  void make_dirs(const std::string&) override { ++mutations; }
};

// Replaces the text from the last "checksum: " line on with a correct "checksum: blake2b-256:<hex>\n" over
// everything before it (the rule both the bundle and the record use).
inline void fix_checksum(std::string& text) {
  const std::string_view key = "checksum: ";
  std::size_t at = text.rfind(std::string("\n") + std::string(key));
  if (at == std::string::npos) return;
  const std::string prefix = text.substr(0, at + 1);
  text = prefix + std::string(key) + "blake2b-256:" + board::to_hex(board::blake2b_256(prefix)) + "\n";
}

inline void config_validator(const toml::table&, const board::Bundle& bundle, config::Diagnostics& diag) {
  const config::LoadResult r = config::load_config(bundle.config_toml, "bundle config");
  for (const auto& d : r.diagnostics.errors) diag.errors.push_back(d);
}

inline void check_one_bundle(const std::string& bytes, const board::SignaturePolicy& policy) {
  namespace b = board;
  try {
    const b::Bundle bundle = b::decode_bundle(bytes, "fuzz.bundle");
    const b::Bundle back = b::decode_bundle(bundle.encode(), "re-encoded");
    VF2_FUZZ_CHECK(back.config_toml == bundle.config_toml && back.map_hash == bundle.map_hash);
    VF2_FUZZ_CHECK(back.signature.has_value() == bundle.signature.has_value());
    if (bundle.signature) {
      VF2_FUZZ_CHECK(back.signature->key_id == bundle.signature->key_id);
      VF2_FUZZ_CHECK(back.signature->bytes == bundle.signature->bytes);
    }
    VF2_FUZZ_CHECK(back.content_id() == bundle.content_id());
  } catch (const b::BundleError& e) {
    VF2_FUZZ_CHECK(e.offset() <= bytes.size());
  }
  const b::BundleCheck c = b::check_bundle(bytes, "fuzz.bundle", policy, config_validator);
  if (!c.bundle) VF2_FUZZ_CHECK(!c.errors.empty());
}

inline void fuzz_flash_store(const std::uint8_t* data, std::size_t size) {
  namespace b = board;
  ByteReader in(data, size);
  const std::uint8_t mode = in.u8();
  const auto take = [&](std::size_t n) {
    n = n > in.remaining() ? in.remaining() : n;
    std::string s(reinterpret_cast<const char*>(in.rest()), n);
    in.skip(n);
    return s;
  };
  std::string slot_a = take(in.u16());
  std::string slot_b = take(in.u16());
  std::string record = take(in.remaining());
  if ((mode & 1U) != 0) {
    fix_checksum(slot_a);
    fix_checksum(slot_b);
  }
  if ((mode & 2U) != 0) fix_checksum(record);

  b::SignaturePolicy policy;
  policy.require_signature = (mode & 4U) != 0;
  if (policy.require_signature) {
    b::PublicKey key;
    key.bytes.fill(0x5A);
    policy.trusted_key = key;
  }

  check_one_bundle(slot_a, policy);
  check_one_bundle(slot_b, policy);
  try {
    const b::ActiveRecord r = b::decode_record(record, "fuzz.active");
    const b::ActiveRecord back = b::decode_record(b::encode_record(r), "re-encoded");
    VF2_FUZZ_CHECK(back.active == r.active && back.generation == r.generation && back.reason == r.reason);
  } catch (const b::BundleError& e) {
    VF2_FUZZ_CHECK(e.offset() <= record.size());
  }
  try {
    (void)b::decode_public_key(record, "fuzz.pub");
  } catch (const b::KeyError&) {
  }

  MemoryFileSystem fs;
  b::FlashStore store(fs, "store", policy, config_validator);
  fs.files[store.slot_path(b::Slot::A)] = slot_a;
  fs.files[store.slot_path(b::Slot::B)] = slot_b;
  fs.files[store.record_path()] = record;
  const b::LoadReport load = store.load_active();
  VF2_FUZZ_CHECK(!load.summary.empty());
  VF2_FUZZ_CHECK(load.armable() == load.slot.has_value());
  if (load.armable()) {
    const std::string& bytes = *load.slot == b::Slot::A ? slot_a : slot_b;
    VF2_FUZZ_CHECK(b::check_bundle(bytes, "slot", policy, config_validator).ok());
  } else {
    VF2_FUZZ_CHECK(!load.errors.empty());
  }
  (void)store.status();
  VF2_FUZZ_CHECK(fs.mutations == 0);
}

}  // namespace vf2::fuzz
