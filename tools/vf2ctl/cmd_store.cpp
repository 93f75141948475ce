// vf2ctl keygen / sign / verify / flash / status / rollback: the technician's side of the A/B flash
// store (boards/common/include/vf2/board/flash_store.hpp; walkthrough in boards/common/README.md).
#include <sys/stat.h>

#include <iostream>

#include "cmd_common_map.hpp"
#include "command_registry.hpp"
#include "vf2/board/flash_store.hpp"
#include "vf2/board/map_file.hpp"
#include "vf2/tools/json_out.hpp"

namespace vf2ctl {

// The configuration validator used by sign/verify/flash/status/rollback. Empty here: the store always
// checks that the TOML parses; the full schema validator is installed by the validate command's
// registration (it assigns this function) once it exists.
vf2::board::BundleValidator& bundle_validator() {
  static vf2::board::BundleValidator v;
  return v;
}

namespace {

using namespace vf2::board;

constexpr const char* kDefaultStore = "/var/lib/vf2/store";
constexpr const char* kDefaultTrustedKey = "/etc/vf2/trusted.pub";

using vf2::tools::Json;

// Every --json result of the store commands: one pretty-printed document on stdout.
void print_json(const Json& doc) { std::cout << vf2::tools::json_text(doc) << "\n"; }

bool file_exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

// Options shared by the commands that judge bundles.
struct PolicyArgs {
  std::string pub;            // trusted public key file
  std::string policy = "require";
  void add(CLI::App* c) {
    c->add_option("--pub", pub, std::string("Trusted public key (PREFIX.pub); default ") + kDefaultTrustedKey + " if it exists");
    c->add_option("--policy", policy,
                  "require: unsigned or wrongly signed bundles are refused (bridge_pc); warn: they are accepted with a "
                  "warning (sim)")
        ->check(CLI::IsMember({"require", "warn"}));
  }
  SignaturePolicy resolve() const {
    SignaturePolicy p;
    p.require_signature = policy == "require";
    const std::string path = !pub.empty() ? pub : (file_exists(kDefaultTrustedKey) ? kDefaultTrustedKey : "");
    if (!path.empty()) p.trusted_key = read_public_key_file(path);
    return p;
  }
};

std::string read_text(const std::string& path, const char* what) {
  PosixFileSystem fs;
  auto t = fs.read(path);
  if (!t) throw std::runtime_error(path + ": " + what + " not found");
  return *t;
}

// The map hash a configuration names ([map] hash = "blake2b-256:<hex>"); "" (not pinned) names none. The text
// has passed the reader's format check (load_and_validate) before this is called.
std::optional<ContentHash> config_map_hash(const std::string& hash_text) {
  std::string_view v = hash_text;
  if (v.empty()) return std::nullopt;
  if (v.starts_with("blake2b-256:")) v.remove_prefix(12);
  return hash_from_hex(v);
}

void print_check(const std::string& what, const BundleCheck& c) {
  for (const auto& e : c.errors) std::cerr << "error: " << e << "\n";
  for (const auto& w : c.warnings) std::cerr << "warning: " << w << "\n";
  std::cout << what << (c.ok() ? ": OK" : ": INVALID") << "\n";
}

void add_keygen(CLI::App& app, int& exit_code) {
  struct Args {
    std::string prefix;
    bool force = false;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("keygen", "Generate an Ed25519 key pair: PREFIX.pub (0644) and PREFIX.key (0600)");
  c->add_option("--out", a->prefix, "Path prefix of the two files")->required();
  c->add_flag("--force", a->force, "Replace existing key files");
  c->add_flag("--json", a->json, "Print the result as JSON");
  c->callback([a, &exit_code] {
    try {
      const KeyPair k = generate_keypair();
      write_keypair_files(a->prefix, k, a->force);
      if (a->json)
        print_json({{"public_key", a->prefix + ".pub"},
                    {"secret_key", a->prefix + ".key"},
                    {"key_id", k.public_key.id()}});
      else
        std::cout << "wrote " << a->prefix << ".pub (0644) and " << a->prefix << ".key (0600), key id " << k.public_key.id()
                  << "\nkeep " << a->prefix << ".key secret; install " << a->prefix
                  << ".pub on the control PC (e.g. " << kDefaultTrustedKey << ")\n";
      exit_code = kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "vf2ctl keygen: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });
}

void add_sign(CLI::App& app, int& exit_code) {
  struct Args {
    std::string config, key, map, out;
    bool unsigned_bundle = false, force = false, json = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("sign", "Bundle a configuration with its map's hash and sign it (Ed25519)");
  c->add_option("config", a->config, "Configuration file (TOML)")->required();
  c->add_option("-o,--out", a->out, "Bundle file to write")->required();
  auto* key = c->add_option("--key", a->key, "Secret key (PREFIX.key from vf2ctl keygen)");
  auto* uns = c->add_flag("--unsigned", a->unsigned_bundle, "Write an unsigned bundle (only the sim board accepts it)");
  key->excludes(uns);
  c->add_option("--map", a->map, "Map file the configuration uses: its hash is verified and recorded in the bundle");
  c->add_flag("--force", a->force, "Replace the output file if it exists");
  c->add_flag("--json", a->json, "Print the result as JSON");
  c->callback([a, &exit_code] {
    try {
      if (a->key.empty() && !a->unsigned_bundle) {
        std::cerr << "vf2ctl sign: give --key PREFIX.key, or --unsigned for a sim-only bundle\n";
        exit_code = kExitUsage;
        return;
      }
      PosixFileSystem fs;
      if (!a->force && fs.read(a->out)) throw std::runtime_error(a->out + ": already exists; use --force to replace it");
      // The same validation as `vf2ctl validate CONFIG [--map MAP]`, with the same messages: sign accepts
      // exactly what validate accepts (and a map whose hash differs from a pinned map.hash is refused there).
      const Validated v = load_and_validate(a->config, a->map);
      if (!v.result.ok()) {
        std::cerr << v.result.diagnostics.to_string() << "vf2ctl sign: " << a->config << ": "
                  << v.result.diagnostics.errors.size() << " error(s), nothing written; fix them (`vf2ctl validate "
                  << a->config << (a->map.empty() ? "" : " --map " + a->map) << "` lists the same)\n";
        exit_code = kExitFailed;
        return;
      }
      std::cerr << v.result.diagnostics.to_string();  // the warnings
      const std::string text = read_text(a->config, "configuration");
      // An unpinned map (map.hash = "") stays unpinned unless --map is given, which pins that map's hash.
      std::optional<ContentHash> map_hash = config_map_hash(v.result.config.map_file.hash);
      if (!a->map.empty()) map_hash = v.map->hash;  // read strictly by load_and_validate; equal to map.hash if pinned
      std::optional<SecretKey> sk;
      if (!a->key.empty()) sk = read_secret_key_file(a->key);
      const Bundle b = make_bundle(text, map_hash, sk ? &*sk : nullptr);
      const std::string bytes = b.encode();
      // Check what we are about to hand out with the same checks flash applies (signature aside).
      SignaturePolicy self{false, sk ? std::optional<PublicKey>(sk->public_key()) : std::nullopt};
      const BundleCheck check = check_bundle(bytes, a->out, self, bundle_validator());
      if (!check.errors.empty()) {
        print_check(a->config, check);
        exit_code = kExitFailed;
        return;
      }
      write_file_atomically(fs, a->out, bytes);
      if (a->json)
        print_json({{"bundle", a->out},
                    {"content_id", b.content_id()},
                    {"map_hash", map_hash ? Json("blake2b-256:" + to_hex(*map_hash)) : Json()},
                    {"key_id", sk ? Json(sk->public_key().id()) : Json()}});
      else
        std::cout << "wrote " << a->out << (sk ? " signed by key " + sk->public_key().id() : std::string(" (unsigned)"))
                  << ", map " << (map_hash ? "blake2b-256:" + to_hex(*map_hash)
                                           : std::string("not pinned (any map is accepted; --map FILE pins one)"))
                  << "\n";
      exit_code = kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "vf2ctl sign: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });
}

void add_verify(CLI::App& app, int& exit_code) {
  struct Args {
    std::string bundle, map;
    PolicyArgs policy;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("verify", "Check a bundle: framing, checksum, signature, TOML, validation (and its map)");
  c->add_option("bundle", a->bundle, "Bundle file")->required();
  c->add_option("--map", a->map, "Map file: must be intact and be the one the bundle names");
  a->policy.add(c);
  c->add_flag("--json", a->json, "Print the result as JSON");
  c->callback([a, &exit_code] {
    try {
      const std::string bytes = read_text(a->bundle, "bundle");
      BundleCheck check = check_bundle(bytes, a->bundle, a->policy.resolve(), bundle_validator());
      if (!a->map.empty() && check.bundle) {
        try {
          const MapFile m = read_map_file(a->map);
          if (!check.bundle->map_hash) check.errors.push_back(a->bundle + ": the bundle names no map, but --map was given");
          else if (*check.bundle->map_hash != m.hash)
            check.errors.push_back(a->map + ": hash " + to_hex(m.hash) + " differs from the bundle's map-hash " +
                                   to_hex(*check.bundle->map_hash) + ": the daemon would refuse this map");
        } catch (const std::exception& e) {
          check.errors.emplace_back(e.what());
        }
      }
      if (a->json) {
        Json doc{{"bundle", a->bundle}, {"ok", check.ok()}};
        if (check.bundle) {
          doc["content_id"] = check.bundle->content_id();
          doc["signed_by"] = check.bundle->signature ? Json(check.bundle->signature->key_id) : Json();
          doc["map_hash"] = check.bundle->map_hash ? Json("blake2b-256:" + to_hex(*check.bundle->map_hash)) : Json();
        }
        doc["errors"] = check.errors;
        doc["warnings"] = check.warnings;
        print_json(doc);
      } else {
        print_check(a->bundle, check);
      }
      exit_code = check.ok() ? kExitOk : kExitFailed;
    } catch (const std::exception& e) {
      std::cerr << "vf2ctl verify: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });
}

void print_result(const char* cmd, const StoreResult& r, bool json) {
  if (json) {
    print_json({{"ok", r.ok},
                {"active", r.active ? Json(to_string(*r.active)) : Json()},
                {"generation", r.generation},
                {"message", r.message},
                {"errors", r.errors},
                {"warnings", r.warnings}});
    return;
  }
  for (const auto& e : r.errors) std::cerr << "error: " << e << "\n";
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  (r.ok ? std::cout : std::cerr) << "vf2ctl " << cmd << ": " << r.message << "\n";
}

struct StoreArgs {
  std::string store = kDefaultStore;
  PolicyArgs policy;
  bool json = false;
  void add(CLI::App* c) {
    c->add_option("--store", store, "Store directory")->capture_default_str();
    policy.add(c);
    c->add_flag("--json", json, "Print the result as JSON");
  }
};

void add_flash(CLI::App& app, int& exit_code) {
  struct Args {
    std::string bundle, map, note;
    StoreArgs s;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("flash", "Write a bundle into the inactive slot, verify it, then make it active atomically");
  c->add_option("bundle", a->bundle, "Bundle file (from vf2ctl sign)")->required();
  c->add_option("--map", a->map, "Map file installed with it: refused unless it is intact and the one the bundle names");
  c->add_option("--note", a->note, "Recorded in the active-slot record (who, why)");
  a->s.add(c);
  c->callback([a, &exit_code] {
    try {
      const std::string bytes = read_text(a->bundle, "bundle");
      if (!a->map.empty()) {
        const MapFile m = read_map_file(a->map);
        const Bundle b = decode_bundle(bytes, a->bundle);
        if (!b.map_hash || *b.map_hash != m.hash)
          throw std::runtime_error(a->map + ": hash " + to_hex(m.hash) + " is not the map the bundle names (" +
                                   (b.map_hash ? to_hex(*b.map_hash) : std::string("none")) + "); nothing flashed");
      }
      PosixFileSystem fs;
      FlashStore store(fs, a->s.store, a->s.policy.resolve(), bundle_validator());
      const StoreResult r = store.flash(bytes, a->note.empty() ? "from " + a->bundle : a->note);
      print_result("flash", r, a->s.json);
      exit_code = r.ok ? kExitOk : kExitFailed;
    } catch (const std::exception& e) {
      std::cerr << "vf2ctl flash: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });
}

void add_rollback(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<StoreArgs>();
  auto* c = app.add_subcommand("rollback", "Make the last-known-good slot active again (after checking it); once: a second rollback is refused");
  a->add(c);
  c->callback([a, &exit_code] {
    try {
      PosixFileSystem fs;
      FlashStore store(fs, a->store, a->policy.resolve(), bundle_validator());
      const StoreResult r = store.rollback();
      print_result("rollback", r, a->json);
      exit_code = r.ok ? kExitOk : kExitFailed;
    } catch (const std::exception& e) {
      std::cerr << "vf2ctl rollback: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });
}

void add_status(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<StoreArgs>();
  auto* c = app.add_subcommand("status", "Which slot is active and why, each slot's state, and what the daemon will load");
  a->add(c);
  c->callback([a, &exit_code] {
    try {
      PosixFileSystem fs;
      FlashStore store(fs, a->store, a->policy.resolve(), bundle_validator());
      const StoreStatus s = store.status();
      auto slot_json = [](const SlotStatus& st) {
        Json j{{"slot", to_string(st.slot)}, {"present", st.present}, {"valid", st.check.ok()}};
        if (st.check.bundle) {
          j["content_id"] = st.check.bundle->content_id();
          j["signed_by"] = st.check.bundle->signature ? Json(st.check.bundle->signature->key_id) : Json();
        }
        j["errors"] = st.check.errors;
        j["warnings"] = st.check.warnings;
        return j;
      };
      if (a->json) {
        const Json record = s.record ? Json{{"active", to_string(s.record->active)},
                                            {"generation", s.record->generation},
                                            {"reason", s.record->reason}}
                                     : Json();
        print_json({{"store", a->store},
                    {"record", record},
                    {"record_error", s.record_error},
                    {"slots", {slot_json(s.slots[0]), slot_json(s.slots[1])}},
                    {"load",
                     {{"armable", s.load.armable()},
                      {"slot", s.load.slot ? Json(to_string(*s.load.slot)) : Json()},
                      {"fell_back", s.load.fell_back},
                      {"summary", s.load.summary},
                      {"errors", s.load.errors},
                      {"warnings", s.load.warnings}}}});
      } else {
        std::cout << "store " << a->store << "\n";
        if (s.record)
          std::cout << "  active slot " << to_string(s.record->active) << ", generation " << s.record->generation << ": "
                    << s.record->reason << "\n";
        else
          std::cout << "  active record: " << (s.record_present ? s.record_error : std::string("none (nothing flashed yet)")) << "\n";
        for (const SlotStatus& st : s.slots) {
          std::cout << "  slot " << to_string(st.slot) << ": ";
          if (!st.present) std::cout << "empty\n";
          else if (st.check.ok())
            std::cout << "valid, bundle " << st.check.bundle->content_id().substr(0, 16)
                      << (st.check.bundle->signature ? ", signed by " + st.check.bundle->signature->key_id : std::string(", unsigned"))
                      << "\n";
          else
            std::cout << "INVALID\n";
          for (const auto& e : st.check.errors)
            if (st.present) std::cout << "      error: " << e << "\n";
          for (const auto& w : st.check.warnings) std::cout << "      warning: " << w << "\n";
        }
        std::cout << "  at start: " << s.load.summary << "\n";
      }
      exit_code = s.load.armable() ? kExitOk : kExitFailed;
    } catch (const std::exception& e) {
      std::cerr << "vf2ctl status: " << e.what() << "\n";
      exit_code = kExitFailed;
    }
  });
}

const Registrar kStoreCommands{[](CLI::App& app, int& exit_code) {
  add_keygen(app, exit_code);
  add_sign(app, exit_code);
  add_verify(app, exit_code);
  add_flash(app, exit_code);
  add_status(app, exit_code);
  add_rollback(app, exit_code);
}};

}  // namespace
}  // namespace vf2ctl
