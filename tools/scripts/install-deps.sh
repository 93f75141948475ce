#!/usr/bin/env bash
# Installs every build, test and tool dependency of vf2 on Debian 12 (bookworm), as root.
# Idempotent: packages already present are left alone; apt is only touched when something is missing.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  g++ clang lld libclang-rt-14-dev
  libeigen3-dev catch2 libtomlplusplus-dev libcli11-dev libbenchmark-dev
  libserialport-dev libftdi1-dev libsodium-dev libnanoflann-dev nlohmann-json3-dev zlib1g-dev
  libzstd-dev  # zstd-compressed MCAP chunks (tools/viewer)
  g++-aarch64-linux-gnu
  rt-tests socat ccache
  dpkg-dev  # dpkg-shlibdeps: the Depends of the .deb packages (cpack, cmake/Vf2Package.cmake)
  python3 python3-matplotlib
  nodejs chromium chromium-driver libjs-three python3-selenium python3-websockets
)
# The operator station's tests (tests/viewer): an MCAP reader we did not write, @mcap/core from npm, and
# Foxglove's zstd decompressor @foxglove/wasm-zstd for the compressed chunks, pinned
# by tests/viewer/node/package-lock.json and installed there (test time only; nothing of it is shipped).
install_npm_checkers() {
  local here node_dir
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  node_dir="$here/tests/viewer/node"
  [ -d "$node_dir/node_modules/@mcap/core" ] && [ -d "$node_dir/node_modules/@foxglove/wasm-zstd" ] && return 0
  if ! command -v npm >/dev/null; then
    echo "install-deps: npm missing; installing Debian's npm"
    ${SUDO:-} apt-get install -y -qq --no-install-recommends npm
  fi
  echo "install-deps: npm ci in $node_dir (@mcap/core, @foxglove/wasm-zstd, pinned)"
  (cd "$node_dir" && npm ci --no-audit --no-fund)
}
trap install_npm_checkers EXIT

# --cross-arm64: also what tools/scripts/cross-aarch64.sh needs (the aarch64 cross build of the daemon and the
# tools, tested under qemu-user). Not by default: it adds the arm64 architecture to dpkg. libftdi1-dev:arm64 is
# deliberately NOT installed: it is not Multi-Arch: same in Debian 12 and would remove the host's libftdi1-dev;
# the runtime library libftdi1-2:arm64 with the host's header is enough (the script writes the .pc file).
if [ "${1:-}" = "--cross-arm64" ]; then
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    echo "install-deps: dpkg --add-architecture arm64"
    ${SUDO_CMD:-$( [ "$(id -u)" -ne 0 ] && echo sudo )} dpkg --add-architecture arm64
  fi
  PACKAGES+=(crossbuild-essential-arm64 qemu-user-static file libserialport-dev:arm64 libsodium-dev:arm64
             libtomlplusplus-dev:arm64 libbenchmark-dev:arm64 zlib1g-dev:arm64 libzstd-dev:arm64 libftdi1-2:arm64 libusb-1.0-0-dev:arm64)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
