# vf2bench — speed and memory are measured here (Google Benchmark and custom latency runs), never
# asserted by timed unit tests. Each bench_*.cpp registers one sub-command (see bench_registry.hpp).
find_package(benchmark REQUIRED)
file(GLOB VF2BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(vf2bench ${VF2BENCH_SOURCES})
target_link_libraries(vf2bench PRIVATE vf2::core vf2_warnings benchmark::benchmark)
foreach(lib vf2_config vf2_hal vf2_mocks vf2_rtos vf2_boards_sim vf2_board_common)
  if(TARGET ${lib})
    target_link_libraries(vf2bench PRIVATE ${lib})
  endif()
endforeach()
# The kd-tree baseline of `vf2bench step` (nanoflann stays out of core/).
find_package(nanoflann REQUIRED)
target_link_libraries(vf2bench PRIVATE nanoflann::nanoflann)
install(TARGETS vf2bench)
