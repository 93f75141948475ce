# vf2map — point-cloud import into the vf2 map file, and map inspection (boards/common does the work).
add_executable(vf2map main.cpp)
target_link_libraries(vf2map PRIVATE vf2::board_common vf2::config CLI11::CLI11 vf2_tools_common vf2_warnings)
install(TARGETS vf2map)
