# vf2d — the daemon: `--board sim --scenario NAME` (anywhere) or `--board bridge_pc` (the site).
find_package(ZLIB REQUIRED)  # the sim's telemetry.csv.gz (zlib1g-dev)
add_executable(vf2d main.cpp)
target_link_libraries(vf2d PRIVATE vf2::hil vf2::boards_bridge_pc vf2::viewer CLI11::CLI11 ZLIB::ZLIB vf2::version vf2_tools_common vf2_warnings)
install(TARGETS vf2d)
