# Cross build for 64-bit ARM targets with Debian's g++-aarch64-linux-gnu (crossbuild-essential-arm64).
# Two uses:
#  * the `aarch64` preset: core/ and its tests only (VF2_CORE_ONLY) — Eigen and Catch2 are header-only and
#    architecture-independent, so the host's copies under /usr/include serve the target too;
#  * tools/scripts/cross-aarch64.sh: the daemon, the tools and the core/driver tests, against Debian's
#    multiarch arm64 libraries (`dpkg --add-architecture arm64`, lib…-dev:arm64 in /usr/lib/aarch64-linux-gnu).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# No fused multiply-add contraction: GCC fuses a*b+c into one fmadd on aarch64 by default (one rounding
# instead of two); the x86-64 baseline has no FMA, so the same source computes other bits there. Not enough
# alone (session 8, tools/scripts/results/aarch64-qemu.txt): core's narrow-passage scenario
# (test_field_scenarios.cpp, scenario 5) peaks at 187 °/s under qemu without this flag and 146 °/s with it,
# against 6 °/s on the host; on the host itself a 1e-15 m change of that scenario's sweep gives 126 °/s: the
# scenario passes on x86-64 by the luck of its rounding (results file; a finding for the field, not the port).
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")
# The cross toolchain's own root, then the multiarch tree (/usr/lib/aarch64-linux-gnu, found through
# CMAKE_LIBRARY_ARCHITECTURE; the arch-independent headers and CMake packages of /usr/include, /usr/share).
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# pkg-config: the arm64 .pc files only (never the host's x86_64 ones). VF2_CROSS_PKG_CONFIG_EXTRA: a folder
# with .pc files Debian cannot co-install (libftdi1-dev is not Multi-Arch: same; the script writes one).
set(ENV{PKG_CONFIG_LIBDIR} "$ENV{VF2_CROSS_PKG_CONFIG_EXTRA}:/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
# Test binaries cannot run on the x86_64 host directly: with qemu-user-static installed, pass
# -DCMAKE_CROSSCOMPILING_EMULATOR=qemu-aarch64-static (the script does; binfmt is not needed).
