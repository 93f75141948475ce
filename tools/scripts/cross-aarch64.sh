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
#   VF2_JOBS (default 2) build jobs; VF2_CROSS_RESULT=FILE writes what ran and its times there with provenance
#   (the committed tools/scripts/results/aarch64-qemu.txt); VF2_CROSS_TESTS_ONLY=1 skips configure and build.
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
mkdir -p "$build/pkgconfig" "$build/pkgconfig/lib"
# The link name libftdi1.so (which libftdi1-dev would own) as a symlink in the build folder, so the .pc says
# -lftdi1: an absolute path in Libs lands among the link options, before the objects, and the linker drops it.
ln -sfn /usr/lib/aarch64-linux-gnu/libftdi1.so.2 "$build/pkgconfig/lib/libftdi1.so"
cat >"$build/pkgconfig/libftdi1.pc" <<PC
# Written by tools/scripts/cross-aarch64.sh: the host's libftdi1 header with the arm64 runtime library.
Name: libftdi1
Description: libftdi1 for aarch64 (header of libftdi1-dev, library of libftdi1-2:arm64)
Version: 1.5
Requires: libusb-1.0
Libs: -L$build/pkgconfig/lib -lftdi1
Cflags: -I/usr/include/libftdi1
PC
export VF2_CROSS_PKG_CONFIG_EXTRA="$build/pkgconfig"
report="$(mktemp)"
say() { echo "cross-aarch64: $*" | tee -a "$report"; }
t0=$SECONDS
targets=(vf2d vf2ctl vf2hil vf2_core_tests vf2_config_tests vf2_drivers_falcon_tests vf2_drivers_denso_tests vf2_drivers_can_tests)
if [ -z "${VF2_CROSS_TESTS_ONLY:-}" ]; then
[ -f "$build/CMakeCache.txt" ] && ! grep -q "^VF2_LIBFTDI1_LIBRARIES:INTERNAL=ftdi1" "$build/CMakeCache.txt" && rm -f "$build/CMakeCache.txt"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/toolchain/aarch64-linux-gnu.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DVF2_WERROR=OFF -DCMAKE_CROSSCOMPILING_EMULATOR=qemu-aarch64-static >"$build/configure.log" 2>&1 ||
  { tail -30 "$build/configure.log"; exit 1; }
say "configured in $((SECONDS - t0)) s"
t1=$SECONDS
nice cmake --build "$build" --target "${targets[@]}" -j"$jobs"
say "built ${targets[*]} in $((SECONDS - t1)) s (-j$jobs, $(awk '/^CMAKE_BUILD_TYPE:/ {split($0, a, "="); print a[2]}' "$build/CMakeCache.txt"), $(awk '$4 ~ /\.o$/' "$build/.ninja_log" 2>/dev/null | wc -l) objects in .ninja_log)"
fi
file "$build/tools/vf2d/vf2d" | grep -q "ARM aarch64" || { echo "cross-aarch64: vf2d is not an aarch64 executable" >&2; exit 1; }
run() { qemu-aarch64-static -L / "$@"; }
t2=$SECONDS
fail=0
for t in vf2_core_tests vf2_config_tests vf2_drivers_falcon_tests vf2_drivers_denso_tests vf2_drivers_can_tests; do
  exe=$(find "$build/tests" -name "$t" -type f -perm -u+x | head -1)
  # Real-time pty / kernel-CAN cases need the host's devices and timing: the hidden tags stay hidden here too.
  ts=$SECONDS
  if run "$exe" >"$build/$t.log" 2>&1; then say "$t passed under qemu in $((SECONDS - ts)) s ($(grep -E '^(All tests passed|test cases)' "$build/$t.log" | tail -1))"
  else say "$t FAILED under qemu:"; tail -20 "$build/$t.log" | tee -a "$report"; fail=1; fi
done
say "vf2d --version under qemu: $(run "$build/tools/vf2d/vf2d" --version)"
say "vf2ctl --version under qemu: $(run "$build/tools/vf2ctl/vf2ctl" --version)"
say "file vf2d: $(file -b "$build/tools/vf2d/vf2d" | cut -d, -f1-2)"
out=$(mktemp -d)
if run "$build/tools/vf2d/vf2d" --board sim --scenario ibeam-blast --quick --out "$out/run" --no-status >"$build/main-job.log" 2>&1 &&
   grep -q '"passed": true' "$out/run/summary.json"; then
  say "main job (ibeam-blast --quick) passed under qemu ($(grep -o '"min_clearance_m": [0-9.]*' "$out/run/summary.json" | head -1))"
else
  say "main job FAILED under qemu:"; tail -20 "$build/main-job.log" | tee -a "$report"; fail=1
fi
rm -rf "$out"
say "tests under qemu in $((SECONDS - t2)) s; total $((SECONDS - t0)) s; verdict $([ $fail -eq 0 ] && echo PASSED || echo FAILED)"
if [ -n "${VF2_CROSS_RESULT:-}" ]; then
  {
    echo "# aarch64 cross build and its run under qemu-user (tools/scripts/cross-aarch64.sh)"
    echo "# when: $(date -u +%Y-%m-%dT%H:%M:%SZ); host: $(uname -srm), $(nproc) cores shared; commit: $(git -C "$root" rev-parse --short HEAD)"
    echo "# compiler: $(aarch64-linux-gnu-g++ --version | head -1); emulator: $(qemu-aarch64-static --version | head -1)"
    cat "$report"
  } >"$VF2_CROSS_RESULT"
fi
rm -f "$report"
exit $fail
