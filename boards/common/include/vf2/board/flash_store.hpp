#pragma once
// The A/B flash store of configuration bundles on the control PC.
//
//   STORE/slot-A.bundle   a configuration bundle (bundle.hpp)
//   STORE/slot-B.bundle
//   STORE/active          the active-slot record: which slot is active, a generation counter, why
//
// flash(bundle): check the bundle in memory (framing, checksum, signature policy, TOML, validator) →
// write the INACTIVE slot atomically (slot-X.bundle.tmp, fsync, rename, fsync of the directory) → read it
// back and check it again → replace the record atomically (active.tmp, fsync, rename, fsync directory).
// The record's rename is the commit point: a power cut anywhere leaves either the old record (old
// configuration, still intact in its own slot) or the new one (whose slot was durable before it).
// The slot that was active stays as the last-known-good; rollback() makes it active again.
//
// load_active() is what the daemon calls at start: the active slot if it checks out; otherwise, loudly,
// the last-known-good; with neither valid — or no readable record — it refuses to arm. It never writes.
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "vf2/board/bundle.hpp"
#include "vf2/board/file_system.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/config/reader.hpp"

namespace vf2::board {

enum class Slot : std::uint8_t { A, B };
[[nodiscard]] constexpr Slot other(Slot s) { return s == Slot::A ? Slot::B : Slot::A; }
[[nodiscard]] constexpr const char* to_string(Slot s) { return s == Slot::A ? "A" : "B"; }

// bridge_pc: require_signature = true (unsigned or wrongly signed bundles are refused).
// sim: require_signature = false (the same problems are warnings).
struct SignaturePolicy {
  bool require_signature = true;
  std::optional<PublicKey> trusted_key;
};

// The configuration validator the lead wires in (schema + cross-checks). It adds errors/warnings to
// `diag`; any error makes the bundle invalid. The store itself always checks that the TOML parses.
using BundleValidator = std::function<void(const toml::table& config, const Bundle& bundle, config::Diagnostics& diag)>;

struct BundleCheck {
  std::optional<Bundle> bundle;  // set when the framing and checksum are sound (even if other checks fail)
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  [[nodiscard]] bool ok() const { return bundle.has_value() && errors.empty(); }
};
// Every check flash/load applies to a bundle's bytes, without touching any store.
[[nodiscard]] BundleCheck check_bundle(std::string_view bytes, const std::string& source, const SignaturePolicy& policy,
                                       const BundleValidator& validator);

// What the daemon does after load_active(): load the map the configuration names and refuse it unless its
// content hash is the one in the (signed) bundle. Throws MapFormatError for a malformed map and
// std::runtime_error when the bundle names no map or another one.
[[nodiscard]] MapFile load_map_for(const Bundle& bundle, const std::string& map_path);

struct ActiveRecord {
  Slot active = Slot::A;
  std::uint64_t generation = 0;  // +1 on every flash and rollback
  std::string reason;            // one line: what made this slot active
};
// "vf2-store-record 1\nactive: A\ngeneration: 3\nreason: ...\nchecksum: blake2b-256:<hex>\n"
[[nodiscard]] std::string encode_record(const ActiveRecord& r);
[[nodiscard]] ActiveRecord decode_record(std::string_view bytes, const std::string& source);  // throws BundleError

struct SlotStatus {
  Slot slot = Slot::A;
  bool present = false;
  BundleCheck check;
};

struct LoadReport {
  std::optional<Bundle> bundle;  // the configuration to run; empty = refuse to arm
  std::optional<Slot> slot;
  bool fell_back = false;        // the active slot was invalid and the last-known-good was taken
  std::vector<std::string> errors;    // why a slot (or the record) was refused — say these loudly
  std::vector<std::string> warnings;  // e.g. unsigned bundle under the sim policy
  std::string summary;                // one line for the log / vf2ctl status
  [[nodiscard]] bool armable() const { return bundle.has_value(); }
};

struct StoreStatus {
  bool record_present = false;
  std::optional<ActiveRecord> record;
  std::string record_error;
  SlotStatus slots[2];
  LoadReport load;  // what the daemon would do at start
};

struct StoreResult {
  bool ok = false;
  std::optional<Slot> active;  // the active slot afterwards
  std::uint64_t generation = 0;
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  std::string message;
};

class FlashStore {
 public:
  FlashStore(FileSystem& fs, std::string dir, SignaturePolicy policy, BundleValidator validator = {});

  // `note` is appended to the record's reason (e.g. who flashed what); one line, control characters dropped.
  StoreResult flash(std::string_view bundle_bytes, std::string_view note = {});
  StoreResult rollback();
  [[nodiscard]] StoreStatus status();
  [[nodiscard]] LoadReport load_active();

  [[nodiscard]] std::string slot_path(Slot s) const;
  [[nodiscard]] std::string record_path() const;
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  SlotStatus read_slot(Slot s);
  // nullopt + error text when absent (error empty) or unreadable/corrupt (error set).
  std::optional<ActiveRecord> read_record(bool& present, std::string& error);

  FileSystem& fs_;
  std::string dir_;
  SignaturePolicy policy_;
  BundleValidator validator_;
};

}  // namespace vf2::board
