# vf2_tools_common — header-only pieces every command-line tool shares (no library of its own to depend
# on, so no new dependency direction: it needs only CLI11 and nlohmann_json). Tools link it by name.
add_library(vf2_tools_common INTERFACE)
target_include_directories(vf2_tools_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vf2_tools_common INTERFACE CLI11::CLI11 nlohmann_json::nlohmann_json)
