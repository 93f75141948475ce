# Zero allocations in the daemon's steady-state loop (sim board, lockstep): its own executable because
# it replaces the global operator new.
vf2_add_catch_test(NAME vf2_boards_sim_alloc_tests SOURCES test_steady_state_alloc.cpp LIBS vf2::boards_sim)
target_include_directories(vf2_boards_sim_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../boards_sim)
target_compile_options(vf2_boards_sim_alloc_tests PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)  # malloc-backed replacement operator new
