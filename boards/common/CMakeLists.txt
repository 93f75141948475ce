# vf2::board_common — what every board and the technician's tools share: the vf2 map file, the point-cloud
# importers, the A/B flash store with signed configuration bundles, and Ed25519 keys (libsodium).
# Init/tool-time code: it does file I/O and may throw; it never runs on the hot path.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
vf2_glob_library(NAME vf2_board_common EXPORT_NAME board_common
                 PUBLIC vf2::core vf2::config vf2::rtos
                 PRIVATE PkgConfig::SODIUM)
