#include "vf2/board/flash_store.hpp"


namespace vf2::board {

namespace {

// The reason a rollback writes into the record; rollback() recognises its own records by it.
constexpr std::string_view kRolledBackPrefix = "rolled back from slot ";


constexpr std::string_view kRecordMagic = "vf2-store-record 1\n";
constexpr std::string_view kHashPrefix = "blake2b-256:";

std::string one_line(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (out.size() >= 200) break;
    out.push_back(static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? ' ' : c);
  }
  return out;
}

}  // namespace

BundleCheck check_bundle(std::string_view bytes, const std::string& source, const SignaturePolicy& policy,
                         const BundleValidator& validator) {
  BundleCheck c;
  try {
    c.bundle = decode_bundle(bytes, source);
  } catch (const BundleError& e) {
    c.errors.emplace_back(e.what());
    return c;
  }
  const Bundle& b = *c.bundle;
  auto& sig_problems = policy.require_signature ? c.errors : c.warnings;
  const std::string policy_note = policy.require_signature ? "" : " (accepted: this board does not require signatures)";
  if (!b.signature) {
    sig_problems.push_back(source + ": the bundle is not signed" + policy_note);
  } else if (!policy.trusted_key) {
    sig_problems.push_back(source + ": signed by key " + b.signature->key_id +
                           ", but no trusted public key is configured to verify it" + policy_note);
  } else if (b.signature->key_id != policy.trusted_key->id()) {
    sig_problems.push_back(source + ": signed by key " + b.signature->key_id + ", not by the trusted key " +
                           policy.trusted_key->id() + policy_note);
  } else if (!verify_signature(b, *policy.trusted_key)) {
    sig_problems.push_back(source + ": the Ed25519 signature does not verify: the bundle was modified after signing" +
                           policy_note);
  }
  config::Diagnostics diag;
  const auto table = config::parse_toml(b.config_toml, source, diag);  // refuses over-deep keys first
  if (table && validator) validator(*table, b, diag);
  for (const auto& d : diag.errors) c.errors.push_back(config::format(d));
  for (const auto& d : diag.warnings) c.warnings.push_back(config::format(d));
  return c;
}

MapFile load_map_for(const Bundle& bundle, const std::string& map_path) {
  if (!bundle.map_hash) throw std::runtime_error("the configuration bundle names no map (map-hash: none); refusing " + map_path);
  MapFile m = read_map_file(map_path);
  if (m.hash != *bundle.map_hash)
    throw std::runtime_error(map_path + ": content hash " + to_hex(m.hash) + " differs from the configuration's map hash " +
                             to_hex(*bundle.map_hash) + "; refusing the map");
  return m;
}

std::string encode_record(const ActiveRecord& r) {
  std::string out(kRecordMagic);
  out += "active: " + std::string(to_string(r.active)) + "\n";
  out += "generation: " + std::to_string(r.generation) + "\n";
  out += "reason: " + one_line(r.reason) + "\n";
  out += "checksum: " + std::string(kHashPrefix) + to_hex(blake2b_256(out)) + "\n";
  return out;
}

ActiveRecord decode_record(std::string_view b, const std::string& source) {
  if (b.substr(0, kRecordMagic.size()) != kRecordMagic) throw BundleError(source, 0, "expected \"vf2-store-record 1\"");
  std::size_t at = kRecordMagic.size();
  auto field = [&](std::string_view key) {
    const std::string prefix = std::string(key) + ": ";
    if (b.substr(at, prefix.size()) != prefix) throw BundleError(source, at, "expected \"" + prefix + "...\"");
    const std::size_t nl = b.find('\n', at);
    if (nl == std::string_view::npos) throw BundleError(source, b.size(), "truncated record");
    const std::string_view v = b.substr(at + prefix.size(), nl - at - prefix.size());
    at = nl + 1;
    return v;
  };
  ActiveRecord r;
  const std::size_t slot_at = at;
  const std::string_view slot = field("active");
  if (slot == "A") r.active = Slot::A;
  else if (slot == "B") r.active = Slot::B;
  else throw BundleError(source, slot_at, "active must be A or B");
  const std::size_t gen_at = at;
  const std::string_view gen = field("generation");
  if (gen.empty() || gen.size() > 19) throw BundleError(source, gen_at, "generation must be a decimal number");
  for (char c : gen) {
    if (c < '0' || c > '9') throw BundleError(source, gen_at, "generation must be a decimal number");
    r.generation = r.generation * 10 + static_cast<std::uint64_t>(c - '0');
  }
  r.reason = std::string(field("reason"));
  const std::size_t checked_end = at;
  const std::size_t sum_at = at;
  const std::string_view sum = field("checksum");
  const auto h = sum.substr(0, kHashPrefix.size()) == kHashPrefix ? hash_from_hex(sum.substr(kHashPrefix.size())) : std::nullopt;
  if (!h) throw BundleError(source, sum_at, "checksum must be \"blake2b-256:<64 hex>\"");
  if (at != b.size()) throw BundleError(source, at, "unexpected bytes after the checksum line");
  if (blake2b_256(b.substr(0, checked_end)) != *h) throw BundleError(source, sum_at, "checksum mismatch: the record is corrupt");
  if (encode_record(r) != b) throw BundleError(source, 0, "the record is not in canonical form");
  return r;
}

FlashStore::FlashStore(FileSystem& fs, std::string dir, SignaturePolicy policy, BundleValidator validator)
    : fs_(fs), dir_(std::move(dir)), policy_(std::move(policy)), validator_(std::move(validator)) {
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
}

std::string FlashStore::slot_path(Slot s) const { return dir_ + "/slot-" + to_string(s) + ".bundle"; }
std::string FlashStore::record_path() const { return dir_ + "/active"; }

SlotStatus FlashStore::read_slot(Slot s) {
  SlotStatus st;
  st.slot = s;
  std::optional<std::string> bytes;
  try {
    bytes = fs_.read(slot_path(s));
  } catch (const FileSystemError& e) {
    st.present = true;
    st.check.errors.emplace_back(e.what());
    return st;
  }
  if (!bytes) {
    st.check.errors.push_back("slot " + std::string(to_string(s)) + " is empty (" + slot_path(s) + " does not exist)");
    return st;
  }
  st.present = true;
  st.check = check_bundle(*bytes, slot_path(s), policy_, validator_);
  return st;
}

std::optional<ActiveRecord> FlashStore::read_record(bool& present, std::string& error) {
  present = false;
  error.clear();
  try {
    const auto bytes = fs_.read(record_path());
    if (!bytes) return std::nullopt;
    present = true;
    return decode_record(*bytes, record_path());
  } catch (const BundleError& e) {
    present = true;
    error = e.what();
    return std::nullopt;
  } catch (const FileSystemError& e) {
    present = true;
    error = e.what();
    return std::nullopt;
  }
}

LoadReport FlashStore::load_active() {
  LoadReport r;
  bool present = false;
  std::string error;
  const auto record = read_record(present, error);
  if (!record) {
    if (!present) {
      r.errors.push_back("no configuration has been flashed: " + record_path() + " does not exist");
      r.summary = "REFUSING TO ARM: no configuration has been flashed into " + dir_;
    } else {
      r.errors.push_back("the active-slot record is unreadable: " + error);
      r.summary = "REFUSING TO ARM: the active-slot record is unreadable; re-flash a configuration (vf2ctl flash)";
    }
    return r;
  }
  const Slot active = record->active;
  for (const Slot s : {active, other(active)}) {
    SlotStatus st = read_slot(s);
    if (st.check.ok()) {
      r.bundle = std::move(st.check.bundle);
      r.slot = s;
      r.fell_back = s != active;
      for (auto& w : st.check.warnings) r.warnings.push_back(std::move(w));
      r.summary = r.fell_back
                      ? "ACTIVE SLOT " + std::string(to_string(active)) + " IS INVALID — FALLING BACK TO LAST-KNOWN-GOOD SLOT " +
                            to_string(s) + " (bundle " + r.bundle->content_id().substr(0, 16) + ")"
                      : "slot " + std::string(to_string(s)) + " active (generation " + std::to_string(record->generation) +
                            "): " + record->reason;
      return r;
    }
    const std::string role = s == active ? "active slot " : "last-known-good slot ";
    for (auto& e : st.check.errors) r.errors.push_back(role + to_string(s) + ": " + e);
  }
  r.summary = "REFUSING TO ARM: neither slot A nor slot B holds a valid configuration";
  return r;
}

StoreStatus FlashStore::status() {
  StoreStatus s;
  s.record = read_record(s.record_present, s.record_error);
  s.slots[0] = read_slot(Slot::A);
  s.slots[1] = read_slot(Slot::B);
  s.load = load_active();
  return s;
}

StoreResult FlashStore::flash(std::string_view bundle_bytes, std::string_view note) {
  StoreResult res;
  // 1. The bundle must pass every check before the store is touched.
  BundleCheck incoming = check_bundle(bundle_bytes, "bundle", policy_, validator_);
  res.warnings = incoming.warnings;
  if (!incoming.ok()) {
    res.errors = std::move(incoming.errors);
    res.message = "flash refused: the bundle is invalid; the store is unchanged";
    return res;
  }
  try {
    fs_.make_dirs(dir_);
    // 2. Which slot is inactive.
    bool present = false;
    std::string record_error;
    const auto record = read_record(present, record_error);
    Slot target = Slot::A;
    std::uint64_t generation = 1;
    if (record) {
      target = other(record->active);
      generation = record->generation + 1;
      // The daemon is running on the last-known-good because the active slot is invalid: replace the
      // invalid slot, never the only good one.
      if (!read_slot(record->active).check.ok() && read_slot(target).check.ok()) {
        target = record->active;
        res.warnings.push_back("active slot " + std::string(to_string(target)) +
                               " is invalid; it is replaced and the last-known-good slot is kept");
      }
    } else if (present) {
      // An unreadable record means the daemon refuses to arm anyway; write over a slot that is not
      // valid if there is one, so a good bundle is not destroyed needlessly.
      res.warnings.push_back("the active-slot record was unreadable (" + record_error + "); it is replaced");
      if (read_slot(Slot::A).check.ok() && !read_slot(Slot::B).check.ok()) target = Slot::B;
    }
    // 3. Write the inactive slot durably.
    write_file_atomically(fs_, slot_path(target), bundle_bytes);
    // 4. Read back what is on disk and check it again.
    const auto on_disk = fs_.read(slot_path(target));
    if (!on_disk || *on_disk != bundle_bytes) {
      res.errors.push_back(slot_path(target) + ": the slot does not read back as written");
      res.message = "flash failed: slot " + std::string(to_string(target)) + " is unreliable; the active slot is unchanged";
      return res;
    }
    BundleCheck verify = check_bundle(*on_disk, slot_path(target), policy_, validator_);
    if (!verify.ok()) {
      res.errors = std::move(verify.errors);
      res.message = "flash failed: slot " + std::string(to_string(target)) + " does not verify; the active slot is unchanged";
      return res;
    }
    // 5. Commit: flip the record atomically.
    ActiveRecord next;
    next.active = target;
    next.generation = generation;
    next.reason = "flashed bundle " + verify.bundle->content_id().substr(0, 16) +
                  (verify.bundle->signature ? " signed by " + verify.bundle->signature->key_id : std::string(" (unsigned)")) +
                  (note.empty() ? std::string() : "; " + one_line(note));
    write_file_atomically(fs_, record_path(), encode_record(next));
    res.ok = true;
    res.active = target;
    res.generation = generation;
    res.message = "slot " + std::string(to_string(target)) + " is now active (generation " + std::to_string(generation) + ")" +
                  (record && record->active != target ? "; slot " + std::string(to_string(record->active)) + " kept as last-known-good"
                                                      : std::string());
  } catch (const FileSystemError& e) {
    res.errors.emplace_back(e.what());
    res.message = "flash failed on a file operation; the previous active slot is still the active one";
  }
  return res;
}

StoreResult FlashStore::rollback() {
  StoreResult res;
  bool present = false;
  std::string record_error;
  const auto record = read_record(present, record_error);
  if (!record) {
    res.errors.push_back(present ? "the active-slot record is unreadable: " + record_error
                                 : "nothing to roll back: no configuration has been flashed into " + dir_);
    res.message = "rollback refused";
    return res;
  }
  // The store keeps two slots: after a rollback the other slot holds the configuration just rolled back
  // from, which is newer, not older. A second rollback would silently undo the first ("slot B is active
  // again"), so it is refused; going forward again is a flash of that bundle.
  if (record->reason.starts_with(kRolledBackPrefix)) {
    res.errors.push_back("nothing older to roll back to: slot " + std::string(to_string(record->active)) +
                         " is active since a rollback (generation " + std::to_string(record->generation) +
                         "), and slot " + to_string(other(record->active)) +
                         " holds the newer configuration it replaced; to use that one again, flash its bundle");
    res.message = "rollback refused: nothing older to roll back to; slot " + std::string(to_string(record->active)) +
                  " stays active";
    return res;
  }
  const Slot target = other(record->active);
  SlotStatus st = read_slot(target);
  res.warnings = st.check.warnings;
  if (!st.check.ok()) {
    res.errors = std::move(st.check.errors);
    res.message = "rollback refused: the last-known-good slot " + std::string(to_string(target)) +
                  " is not valid; slot " + to_string(record->active) + " stays active";
    return res;
  }
  ActiveRecord next;
  next.active = target;
  next.generation = record->generation + 1;
  next.reason = std::string(kRolledBackPrefix) + to_string(record->active) + " to bundle " +
                st.check.bundle->content_id().substr(0, 16);
  try {
    write_file_atomically(fs_, record_path(), encode_record(next));
  } catch (const FileSystemError& e) {
    res.errors.emplace_back(e.what());
    res.message = "rollback failed on a file operation; slot " + std::string(to_string(record->active)) + " is still active";
    return res;
  }
  res.ok = true;
  res.active = target;
  res.generation = next.generation;
  res.message = "slot " + std::string(to_string(target)) + " is active again (generation " + std::to_string(next.generation) +
                "); slot " + to_string(record->active) + " is now the last-known-good";
  return res;
}

}  // namespace vf2::board
