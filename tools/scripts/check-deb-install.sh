#!/usr/bin/env bash
# `apt install ./vf2_*.deb` on a fresh Debian 12, checked: a minimal bookworm root (debootstrap, once, kept as a
# pristine copy), a fresh copy of it per run, the package built by `cpack -G DEB` copied in, then in the chroot:
#   apt-get install -y ./vf2_<version>_<arch>.deb   (its dependencies from the archive, as on a site PC)
#   vf2d --version, vf2ctl --version, vf2d --board sim --scenario ibeam-blast --quick (summary.json: passed)
#   the system user vf2 in dialout and plugdev, /var/lib/vf2/{store,telemetry} owned by vf2, the unit, the udev
#   rules and the limits file where `dpkg -L vf2` says, and every file dpkg -L lists present.
# The packaged programs find their data under CMAKE_INSTALL_PREFIX, so the package comes from a build folder
# configured with prefix /usr (default build/deb-usr: RelWithDebInfo like the default preset, so ccache serves
# main's objects; only the files naming the install prefix compile again; no tests: they are not packaged).
# Needs root (debootstrap, chroot, mount), debootstrap, dpkg-dev, the network (the Debian mirror of
# /etc/apt/sources.list.d/debian.sources). Never touches the host's packages or users.
# usage: check-deb-install.sh [BUILD_DIR]   env: VF2_DEB_ROOT (default: a folder beside the repository)
#        VF2_DEB=FILE: check that package instead of building one (its build's prefix is not checked then)
#        VF2_DEB_RESULT=FILE writes the transcript and the verdict there (the committed results file).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build/deb-usr}"
base="${VF2_DEB_ROOT:-$(dirname "$root")/vf2-deb-check}"
pristine="$base/bookworm-pristine"
chroot_dir="$base/bookworm"
jobs="${VF2_JOBS:-2}"
t0=$SECONDS
log="$(mktemp)"
say() { echo "check-deb-install: $*" | tee -a "$log"; }
[ "$(id -u)" -eq 0 ] || { echo "check-deb-install: needs root (debootstrap, chroot, mount)" >&2; exit 2; }
command -v debootstrap >/dev/null || { echo "check-deb-install: debootstrap missing (apt-get install debootstrap)" >&2; exit 2; }

# 1. The package, from a /usr-prefixed build folder (or VF2_DEB).
t1=$SECONDS
if [ -n "${VF2_DEB:-}" ]; then
  deb="$VF2_DEB"
  [ -f "$deb" ] || { echo "check-deb-install: VF2_DEB=$deb: no such file" >&2; exit 2; }
  say "package $(basename "$deb") given (VF2_DEB=$deb): not built here, its install prefix not checked"
  version_built=""
else
mkdir -p "$(dirname "$build")"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/toolchain/x86_64-linux-gnu.cmake" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_INSTALL_PREFIX=/usr -DVF2_BUILD_TESTS=OFF >"$build.configure.log" 2>&1 ||
    { tail -30 "$build.configure.log"; exit 1; }
fi
grep -q '^CMAKE_INSTALL_PREFIX:PATH=/usr$' "$build/CMakeCache.txt" ||
  { echo "check-deb-install: $build is not configured with CMAKE_INSTALL_PREFIX=/usr" >&2; exit 2; }
nice cmake --build "$build" -j"$jobs" >"$build/check-deb-build.log" 2>&1 || { tail -30 "$build/check-deb-build.log"; exit 1; }
rm -rf "$build/deb"
(cd "$build" && cpack -G DEB -B "$build/deb" --config "$build/CPackConfig.cmake" >"$build/check-deb-cpack.log" 2>&1) ||
  { tail -30 "$build/check-deb-cpack.log"; exit 1; }
deb=$(ls "$build"/deb/vf2_*.deb)
say "package $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB), built in $((SECONDS - t1)) s"
version_built=$("$build/tools/vf2d/vf2d" --version)

fi
# 2. A fresh Debian 12: the pristine minimal root once, a copy of it for this run.
t2=$SECONDS
if [ ! -x "$pristine/usr/bin/apt-get" ]; then
  rm -rf "$pristine"
  mkdir -p "$base"
  mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  debootstrap --variant=minbase bookworm "$pristine" "${mirror:-http://deb.debian.org/debian}" >"$base/debootstrap.log" 2>&1 ||
    { tail -20 "$base/debootstrap.log"; exit 1; }
  say "debootstrap --variant=minbase bookworm in $((SECONDS - t2)) s"
fi
cleanup() {
  for m in dev/pts dev sys proc; do mountpoint -q "$chroot_dir/$m" && umount -l "$chroot_dir/$m" || true; done
}
trap cleanup EXIT
cleanup
rm -rf "$chroot_dir"
cp -a "$pristine" "$chroot_dir"
# The host's mirror and security suites (so the libraries match what the package was built against).
if [ -f /etc/apt/sources.list.d/debian.sources ]; then
  rm -f "$chroot_dir/etc/apt/sources.list"
  cp /etc/apt/sources.list.d/debian.sources "$chroot_dir/etc/apt/sources.list.d/"
fi
cp /etc/resolv.conf "$chroot_dir/etc/resolv.conf"
mount -t proc proc "$chroot_dir/proc"
mount --rbind /sys "$chroot_dir/sys"
mount --bind /dev "$chroot_dir/dev"
mount --bind /dev/pts "$chroot_dir/dev/pts"
cp "$deb" "$chroot_dir/root/"
in_root() { chroot "$chroot_dir" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root DEBIAN_FRONTEND=noninteractive "$@"; }
say "fresh root: $(in_root cat /etc/debian_version), $(in_root dpkg-query -f '.\n' -W | wc -l) packages"

# 3. apt install ./vf2_*.deb
t3=$SECONDS
in_root apt-get update -qq >>"$log" 2>&1
if ! (cd "$chroot_dir/root" && in_root sh -c "cd /root && apt-get install -y --no-install-recommends ./$(basename "$deb")") >"$base/apt-install.log" 2>&1; then
  tail -30 "$base/apt-install.log"; say "FAILED: apt-get install ./$(basename "$deb")"; exit 1
fi
grep -E '^(Setting up|Get:)' "$base/apt-install.log" | sed 's/^/  /' | grep -E 'Setting up vf2|^  Get' | head -40 >>"$log" || true
say "apt-get install -y ./$(basename "$deb"): $(grep -c '^Setting up' "$base/apt-install.log") packages set up in $((SECONDS - t3)) s"

fail=0
verdict() { if [ "$1" = ok ]; then say "ok: $2"; else say "FAILED: $2"; fail=1; fi; }
v=$(in_root vf2d --version); say "vf2d --version: $v"
if [ -z "$version_built" ]; then say "note: the package was given: its vf2d is not compared with a build here"
elif [ "$v" = "$version_built" ]; then verdict ok "the installed vf2d is the built one ($version_built)"
else verdict no "vf2d --version: '$v', built '$version_built'"; fi
c=$(in_root vf2ctl --version); say "vf2ctl --version: $c"
[[ "$c" == vf2ctl\ * ]] && verdict ok "vf2ctl runs" || verdict no "vf2ctl --version: '$c'"
# The main job, as the vf2 user would run it (a clean working directory, outside any source tree).
t4=$SECONDS
if in_root sh -c 'cd /tmp && vf2d --board sim --scenario ibeam-blast --quick --no-status --out /tmp/main-job' >"$base/main-job.log" 2>&1 &&
   grep -q '"passed": true' "$chroot_dir/tmp/main-job/summary.json"; then
  verdict ok "vf2d --board sim --scenario ibeam-blast --quick passed in $((SECONDS - t4)) s ($(grep -o '"min_clearance_m": [0-9.]*' "$chroot_dir/tmp/main-job/summary.json" | head -1))"
else
  tail -20 "$base/main-job.log" | tee -a "$log"; verdict no "the main job in the fresh root"
fi
# The user, the groups, the state folders.
pw=$(in_root getent passwd vf2 || true)
[ -n "$pw" ] && verdict ok "system user: $pw" || verdict no "no user vf2"
groups=$(in_root id -nG vf2 2>/dev/null || true)
[[ " $groups " == *" dialout "* && " $groups " == *" plugdev "* ]] && verdict ok "vf2's groups: $groups" || verdict no "vf2's groups: '$groups' (want dialout and plugdev)"
for d in /var/lib/vf2/store /var/lib/vf2/telemetry; do
  own=$(in_root stat -c '%U:%G %a' "$d" 2>/dev/null || true)
  [ "$own" = "vf2:vf2 750" ] && verdict ok "$d $own" || verdict no "$d: '$own' (want vf2:vf2 750)"
done
# The unit, the rules, the limits: where the package lists them, and every listed file present.
listed=$(in_root dpkg -L vf2)
for f in /usr/lib/systemd/system/vf2d.service /usr/lib/udev/rules.d/60-vf2.rules /etc/security/limits.d/vf2.conf /usr/bin/vf2d /usr/bin/vf2ctl; do
  if grep -qx "$f" <<<"$listed" && [ -f "$chroot_dir$f" ]; then verdict ok "$f (listed by dpkg -L vf2, present)"; else verdict no "$f not listed or missing"; fi
done
missing=0; n=0
while IFS= read -r f; do
  [ -z "$f" ] || [ "$f" = "/." ] && continue
  n=$((n + 1)); [ -e "$chroot_dir$f" ] || { missing=$((missing + 1)); say "  missing: $f"; }
done <<<"$listed"
[ "$missing" -eq 0 ] && verdict ok "all $n paths dpkg -L vf2 lists are present" || verdict no "$missing of $n listed paths missing"
in_root systemctl --version >/dev/null 2>&1 && verdict no "systemd is in the minimal root (not expected)" || say "note: no systemd in the chroot: the unit is checked as a file; its enable/start is not exercised here"
grep -q 'ExecStart=/usr/bin/vf2d' "$chroot_dir/usr/lib/systemd/system/vf2d.service" && verdict ok "the unit starts /usr/bin/vf2d" || verdict no "the unit's ExecStart"
say "verdict: $([ $fail -eq 0 ] && echo PASSED || echo FAILED) in $((SECONDS - t0)) s (package build $((t2 - t1)) s, root $((t3 - t2)) s, install+checks $((SECONDS - t3)) s)"
if [ -n "${VF2_DEB_RESULT:-}" ]; then
  {
    echo "# apt install ./vf2_*.deb on a fresh Debian 12 (tools/scripts/check-deb-install.sh)"
    echo "# when: $(date -u +%Y-%m-%dT%H:%M:%SZ); host: $(uname -srm); commit: $(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet HEAD -- . ':!tools/scripts/results' || echo -dirty)"
    echo "# package: $(basename "$deb"), $([ -n "${VF2_DEB:-}" ] && echo "given: $VF2_DEB" || echo "built from $build (prefix /usr)"); sha256 $(sha256sum "$deb" | cut -c1-16)…; root: debootstrap --variant=minbase bookworm, the host's mirror and security suites"
    cat "$log"
  } >"$VF2_DEB_RESULT"
fi
rm -f "$log"
exit $fail
