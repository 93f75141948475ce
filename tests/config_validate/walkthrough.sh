#!/bin/sh
# The technician's walkthrough of core/config/README.md, command for command, on a scratch "fresh PC"
# (a store directory and key files under WORKDIR instead of /var/lib/vf2 and /etc/vf2).
# usage: walkthrough.sh VF2CTL VF2MAP CONFIG_DIR WORKDIR
set -eu
VF2CTL=$1 VF2MAP=$2 CONFIG=$3 W=$4
rm -rf "$W" && mkdir -p "$W/keys" "$W/site"
cd "$W"
STORE="$W/store"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect() {  # expect RC command...: run, require the exit code
  want=$1; shift
  set +e; "$@" >"$W/last.out" 2>&1; rc=$?; set -e
  cat "$W/last.out"
  [ "$rc" -eq "$want" ] || fail "'$*' exited $rc, expected $want"
}

echo "== 1. keys"
expect 0 "$VF2CTL" keygen --out keys/site
[ "$(stat -c %a keys/site.key)" = 600 ] || fail "secret key mode is not 0600"
[ "$(stat -c %a keys/site.pub)" = 644 ] || fail "public key mode is not 0644"

echo "== 2. the map (here: the procedural bridge scene; on site: vf2map import scan.pcd ...)"
expect 0 "$VF2MAP" gen --points 20000 --seed 1 --out site/bridge.vf2map
expect 0 "$VF2MAP" info site/bridge.vf2map
HASH=$(sed -n 's/^ *hash *\(blake2b-256:[0-9a-f]*\)$/\1/p' "$W/last.out")
[ -n "$HASH" ] || fail "no hash in vf2map info"

echo "== 3. the configuration: the site example, naming this map and its hash"
sed -e "s|^file = .*|file = \"bridge.vf2map\"|" -e "s|^hash = .*|hash = \"$HASH\"|" \
    "$CONFIG/bridge_pc.toml" >site/site.toml
grep -q "^hash = \"$HASH\"" site/site.toml || fail "hash not set in site.toml"
expect 0 "$VF2CTL" validate site/site.toml
grep -q "valid (0 error(s), 0 warning(s)), checked against map site/bridge.vf2map" "$W/last.out" || fail "not checked against the map"

echo "== 4. sign and verify"
expect 0 "$VF2CTL" sign site/site.toml --key keys/site.key --map site/bridge.vf2map -o site/site.bundle
expect 0 "$VF2CTL" verify site/site.bundle --pub keys/site.pub --map site/bridge.vf2map

echo "== 5. the fresh control PC refuses to arm"
expect 1 "$VF2CTL" status --store "$STORE" --pub keys/site.pub
grep -q "REFUSING TO ARM" "$W/last.out" || fail "fresh store does not refuse to arm"

echo "== 6. flash, status"
expect 0 "$VF2CTL" flash site/site.bundle --store "$STORE" --pub keys/site.pub --map site/bridge.vf2map --note "walkthrough"
expect 0 "$VF2CTL" status --store "$STORE" --pub keys/site.pub
grep -qi "slot A" "$W/last.out" || fail "slot A not active after the first flash"

echo "== 7. a configuration that breaks (4.36) is refused by validate and by sign (the full validation); the store is unchanged"
sed -e "s|^k_f_n = .*|k_f_n = 4.0|" site/site.toml >site/weak.toml
expect 1 "$VF2CTL" validate site/weak.toml
grep -q "violates the no-penetration constraint (4.36)" "$W/last.out" || fail "4.36 message missing"
expect 1 "$VF2CTL" sign site/weak.toml --key keys/site.key --map site/bridge.vf2map -o site/weak.bundle
# The store itself runs the full validation (vf2ctl installs it as the flash store's validator): a
# well-formed, checksummed bundle around the weak configuration, made without vf2ctl, is refused by
# verify and flash even under the sim board's policy; the active slot stays.
python3 - site/weak.toml site/weak.bundle "$HASH" <<'PY'
import hashlib, sys
config = open(sys.argv[1], 'rb').read()
canonical = b"vf2-bundle 1\nmap-hash: " + sys.argv[3].encode() + b"\nconfig-bytes: %d\n" % len(config) + config + b"\n"
body = canonical + b"signature: none\n"
open(sys.argv[2], 'wb').write(body + b"checksum: blake2b-256:" + hashlib.blake2b(body, digest_size=32).hexdigest().encode() + b"\n")
PY
expect 1 "$VF2CTL" verify site/weak.bundle --policy warn
grep -q "violates the no-penetration constraint (4.36)" "$W/last.out" || fail "verify does not run the validation"
expect 1 "$VF2CTL" flash site/weak.bundle --store "$STORE" --policy warn --map site/bridge.vf2map
grep -q "violates the no-penetration constraint (4.36)" "$W/last.out" || fail "flash does not run the validation"
expect 0 "$VF2CTL" status --store "$STORE" --pub keys/site.pub
grep -q "active slot A, generation 1" "$W/last.out" || fail "a refused flash changed the store"

echo "== 8. a second configuration goes into slot B; rollback returns to slot A"
sed -e "s|^speed_override_percent = .*|speed_override_percent = 20.0|" site/site.toml >site/site-v2.toml
expect 0 "$VF2CTL" diff site/site.toml site/site-v2.toml
grep -q "robot_link.speed_override_percent" "$W/last.out" || fail "diff does not show the change"
expect 0 "$VF2CTL" sign site/site-v2.toml --key keys/site.key --map site/bridge.vf2map -o site/site-v2.bundle
expect 0 "$VF2CTL" flash site/site-v2.bundle --store "$STORE" --pub keys/site.pub --map site/bridge.vf2map
expect 0 "$VF2CTL" status --store "$STORE" --pub keys/site.pub
grep -qi "slot B" "$W/last.out" || fail "slot B not active after the second flash"
expect 0 "$VF2CTL" rollback --store "$STORE" --pub keys/site.pub
expect 1 "$VF2CTL" rollback --store "$STORE" --pub keys/site.pub
grep -qF "vf2ctl rollback: rollback refused: nothing older to roll back to; slot A stays active" "$W/last.out" \
  || fail "a second rollback is not refused with 'nothing older to roll back to'"
expect 0 "$VF2CTL" status --store "$STORE" --pub keys/site.pub --json
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['record']['active']=='A' and d['load']['armable'], d" "$W/last.out" || fail "slot A not active after rollback"

echo "== 9. commissioning: per-link clearance at the park pose"
expect 0 "$VF2CTL" clearance --config site/site.toml 0 0 0 0 0 0 200
echo "walkthrough: every step passed"
