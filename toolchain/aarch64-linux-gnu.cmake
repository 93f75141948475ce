# Cross build for 64-bit ARM targets with Debian's g++-aarch64-linux-gnu.
# Only core/ and its tests are built (VF2_CORE_ONLY): Eigen and Catch2 are header-only and
# architecture-independent, so the host's copies under /usr/include serve the target too.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# Test binaries cannot run on the x86_64 host: tests/ registers them without listing their cases.
# With qemu-user installed, run them with: -DCMAKE_CROSSCOMPILING_EMULATOR=qemu-aarch64;-L;/usr/aarch64-linux-gnu
