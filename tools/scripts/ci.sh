#!/usr/bin/env bash
# The one command: install dependencies, then five stages, each timed:
#   1. default  — RelWithDebInfo g++ build, the whole test suite (incl. the quick HIL subset, the 60 s soak and
#                 the quick benchmark collection);
#   2. release  — the site build: the `release` preset (-O3, warnings not errors: VF2_WERROR=OFF) builds the
#                 daemon and the tools, then runs the main job's quick variant with it (vf2d --board sim
#                 --scenario ibeam-blast --quick); the bridge PC runs an optimised build, so CI builds one;
#                 and it builds and runs the core and driver test executables (vf2_core_tests,
#                 vf2_drivers_{can,denso,falcon}_tests) at -O3, where an optimiser-dependent bug would show;
#   3. asan     — every Catch2 test executable (vf2_*_tests: units, drivers against the mocks, sim board, fault
#                 campaign cases, fuzz regressions) again under AddressSanitizer + UndefinedBehaviorSanitizer
#                 (`asan-ci` presets, -O1 -g1, -Wno-maybe-uninitialized: g++ 12's sanitizer false positives in
#                 std::regex). Left out: the command-line tools' CTests (`cmake --workflow --preset asan` runs
#                 those too), and what measures time (soak, benchmarks);
#   4. tsan     — the lock-free structures and the real-time executor's threads (vf2_rtos_tests) under
#                 ThreadSanitizer (the soak's threads under TSan: tools/vf2hil/RELIABILITY.md, by hand);
#   5. fuzz     — every libFuzzer target for VF2_CI_FUZZ_SECONDS (default 10) seconds (tests/fuzz/run_quick.sh).
#   6. aarch64  — optional (not in the default list: VF2_CI_STAGES="… aarch64"): the cross build of the daemon, the
#                 tools and the core/config/driver tests for aarch64 with Debian's multiarch arm64 libraries, the
#                 tests, `vf2d --version` and the quick main job under qemu-user (tools/scripts/cross-aarch64.sh).
#   7. deb-install — optional (VF2_CI_STAGES="… deb-install"; needs root and the network): `apt install
#                 ./vf2_*.deb` in a fresh debootstrapped Debian 12 root, then vf2d --version, the quick main job, the
#                 user, groups, unit, rules and every listed file in it (tools/scripts/check-deb-install.sh).
# VF2_CI_STAGES picks stages (default "default release asan tsan fuzz"), e.g. VF2_CI_STAGES=default for a quick check.
# CI's time is bounded (90 min on 2 cores): a release/sanitizer/fuzz stage starts only if its expected duration still
# fits in VF2_CI_BUDGET_S (default 4800 s = 80 min) after the stages before it; a stage that does not fit is
# reported as SKIPPED (never silently). The default stage always runs. Expected durations: from the stage
# times this script prints (asan: build 16 min of CPU on 2 cores + tests 5.5 min, measured on a loaded
# machine), to be refreshed from later runs.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh

stages=${VF2_CI_STAGES:-"default release asan tsan fuzz"}
budget=${VF2_CI_BUDGET_S:-4800}
timings=()
skipped=()
# release: 1,669 s measured (configure + build of vf2d, vf2ctl, vf2map, vf2hil, vf2bench at -O3 with a cold-ish
# ccache on the loaded 2-core VM beside other builds: 1,663 s; then the quick main job: 6 s), plus the core and
# driver tests: measured cold (no ccache hit, niced, beside four other engineers' builds) 1,868 s to configure and
# build the four executables with their libraries — of which ~1,000 s the 48 test sources, the libraries being
# the ones the tools build anyway — and 59 s to run them; a warm ccache makes the build a few seconds.
# aarch64: measured in session 8 (tools/scripts/results/aarch64-qemu.txt): the cold cross build (no ccache entry for
# the cross compiler) ~2,950 s at -j2 beside three other engineers' builds, then 640 s for the tests, `--version` and
# the quick main job under qemu: 3600 s below. It does not fit the default budget after the other stages (SKIPPED);
# run it alone (VF2_CI_STAGES=aarch64). A warm ccache makes the build a few minutes.
# deb-install: measured in parts (tools/scripts/results/deb-install-bookworm.txt): debootstrap 120 s (once; later runs
# copy the pristine root, 2 s), apt install + the main job + the checks 6-30 s. The /usr-prefixed package build: 1,565 s
# at -j1 nice 10 beside the asan stage's build (session 7, ccache partly warm: the install prefix reaches many
# objects); 900 s assumes an idle machine with a warm ccache. Replace it with the time this stage prints.
declare -A expected=([default]=0 [release]=2800 [asan]=1800 [tsan]=240 [fuzz]=420 [aarch64]=3600 [deb-install]=900)
run_stage() {
  local name=$1; shift
  if (( SECONDS + ${expected[$name]:-0} > budget )); then
    echo "=== ci: stage ${name} SKIPPED: ${SECONDS} s used, ~${expected[$name]} s expected, budget ${budget} s ==="
    skipped+=("${name}")
    return 0
  fi
  local start=$SECONDS
  echo "=== ci: stage ${name} ==="
  "$@"
  timings+=("${name} $((SECONDS - start)) s")
  echo "=== ci: stage ${name} passed in $((SECONDS - start)) s ==="
}

release_stage() {
  cmake --preset release
  cmake --build --preset release --target vf2d vf2ctl vf2map vf2hil vf2bench
  local out
  out=$(mktemp -d /tmp/vf2-ci-release.XXXXXX)
  build/release/tools/vf2d/vf2d --board sim --scenario ibeam-blast --quick --out "$out"
  echo "ci: release main job --quick passed; its output is in $out"
  # The core and the drivers as the site's optimiser builds them. Each executable is run whole (one
  # process, every TEST_CASE), not through CTest's one-process-per-case.
  local tests=(core/vf2_core_tests drivers_can/vf2_drivers_can_tests drivers_denso/vf2_drivers_denso_tests
               drivers_falcon/vf2_drivers_falcon_tests)
  cmake --build --preset release --target "${tests[@]##*/}"
  for t in "${tests[@]}"; do
    (cd "build/release/tests/${t%%/*}" && "./${t##*/}")
  done
  echo "ci: release core and driver tests passed"
}

deb_install_stage() {
  bash tools/scripts/check-deb-install.sh "$PWD/build/deb-usr"
}

aarch64_stage() {
  bash tools/scripts/install-deps.sh --cross-arm64
  bash tools/scripts/cross-aarch64.sh "$PWD/build/aarch64-full"
}

fuzz_stage() {
  FUZZ_SECONDS=${VF2_CI_FUZZ_SECONDS:-10} BUILD_DIR="$PWD/build/fuzz" bash tests/fuzz/run_quick.sh
}

for stage in $stages; do
  case $stage in
    default) run_stage default cmake --workflow --preset default ;;
    release) run_stage release release_stage ;;
    asan) run_stage asan cmake --workflow --preset asan-ci ;;
    tsan) run_stage tsan cmake --workflow --preset tsan-ci ;;
    fuzz) run_stage fuzz fuzz_stage ;;
    aarch64) run_stage aarch64 aarch64_stage ;;
    deb-install) run_stage deb-install deb_install_stage ;;
    *) echo "ci: unknown stage '$stage' (default, release, asan, tsan, fuzz, aarch64, deb-install)" >&2; exit 2 ;;
  esac
done
echo "=== ci: passed: ${timings[*]}; total ${SECONDS} s ==="
if (( ${#skipped[@]} > 0 )); then echo "=== ci: SKIPPED for time: ${skipped[*]} ==="; fi
