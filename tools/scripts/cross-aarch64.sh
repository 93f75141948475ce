#!/usr/bin/env bash
# The aarch64 cross build of the daemon and the tools, and a test run under qemu-user:
#   the core, config and driver tests (Catch2 executables), `vf2d --version`, `vf2ctl --version`, and the main
#   job's quick variant (`vf2d --board sim --scenario ibeam-blast --quick`).
# Needs (Debian 12, as root; install-deps.sh --cross-arm64 installs them): dpkg --add-architecture arm64,
# crossbuild-essential-arm64 qemu-user-static, and lib{serialport,sodium,tomlplusplus,benchmark,zstd}-dev:arm64,
# zlib1g-dev:arm64, libftdi1-2:arm64 + libusb-1.0-0-dev:arm64.
# libftdi1-dev is NOT Multi-Arch: same in Debian 12 — installing libftdi1-dev:arm64 REMOVES the host's
# libftdi1-dev and breaks the native build. So the host's -dev stays; its header (the same on both
# architectures) is used with the arm64 runtime library libftdi1.so.2, through a libftdi1.pc this script writes.
# usage: cross-aarch64.sh [BUILD_DIR]   (default build/aarch64-full; prints the time of each phase)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build/aarch64-full}"
jobs="${VF2_JOBS:-2}"
missing=()
for p in crossbuild-essential-arm64 qemu-user-static libserialport-dev:arm64 libsodium-dev:arm64 libtomlplusplus-dev:arm64 \
         libbenchmark-dev:arm64 zlib1g-dev:arm64 libzstd-dev:arm64 libftdi1-2:arm64 libusb-1.0-0-dev:arm64 libftdi1-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if (( ${#missing[@]} > 0 )); then
  echo "cross-aarch64: missing Debian packages: ${missing[*]} (run tools/scripts/install-deps.sh --cross-arm64)" >&2
  exit 1
fi
mkdir -p "$build/pkgconfig"
cat >"$build/pkgconfig/libftdi1.pc" <<PC
# Written by tools/scripts/cross-aarch64.sh: the host's libftdi1 header with the arm64 runtime library.
Name: libftdi1
Description: libftdi1 for aarch64 (header of libftdi1-dev, library of libftdi1-2:arm64)
Version: 1.5
Requires: libusb-1.0
Libs: /usr/lib/aarch64-linux-gnu/libftdi1.so.2
Cflags: -I/usr/include/libftdi1
PC
export VF2_CROSS_PKG_CONFIG_EXTRA="$build/pkgconfig"
t0=$SECONDS
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/toolchain/aarch64-linux-gnu.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DVF2_WERROR=OFF -DCMAKE_CROSSCOMPILING_EMULATOR=qemu-aarch64-static >"$build/configure.log" 2>&1 ||
  { tail -30 "$build/configure.log"; exit 1; }
echo "cross-aarch64: configured in $((SECONDS - t0)) s"
t1=$SECONDS
targets=(vf2d vf2ctl vf2hil vf2_core_tests vf2_config_tests vf2_drivers_falcon_tests vf2_drivers_denso_tests vf2_drivers_can_tests)
nice cmake --build "$build" --target "${targets[@]}" -j"$jobs"
echo "cross-aarch64: built ${targets[*]} in $((SECONDS - t1)) s"
file "$build/tools/vf2d/vf2d" | grep -q "ARM aarch64" || { echo "cross-aarch64: vf2d is not an aarch64 executable" >&2; exit 1; }
run() { qemu-aarch64-static -L / "$@"; }
t2=$SECONDS
fail=0
for t in vf2_core_tests vf2_config_tests vf2_drivers_falcon_tests vf2_drivers_denso_tests vf2_drivers_can_tests; do
  exe=$(find "$build/tests" -name "$t" -type f -perm -u+x | head -1)
  # Real-time pty / kernel-CAN cases need the host's devices and timing: the hidden tags stay hidden here too.
  if run "$exe" >"$build/$t.log" 2>&1; then echo "cross-aarch64: $t passed under qemu ($(tail -1 "$build/$t.log"))"
  else echo "cross-aarch64: $t FAILED under qemu:"; tail -20 "$build/$t.log"; fail=1; fi
done
run "$build/tools/vf2d/vf2d" --version
run "$build/tools/vf2ctl/vf2ctl" --version
out=$(mktemp -d)
if run "$build/tools/vf2d/vf2d" --board sim --scenario ibeam-blast --quick --out "$out/run" --no-status >"$build/main-job.log" 2>&1 &&
   grep -q '"passed": true' "$out/run/summary.json"; then
  echo "cross-aarch64: main job (ibeam-blast --quick) passed under qemu"
else
  echo "cross-aarch64: main job FAILED under qemu:"; tail -20 "$build/main-job.log"; fail=1
fi
rm -rf "$out"
echo "cross-aarch64: tests under qemu in $((SECONDS - t2)) s; total $((SECONDS - t0)) s"
exit $fail
