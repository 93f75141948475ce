# Zero allocations in the daemon's steady-state loop (sim board, lockstep): its own executable because
# it replaces the global operator new (vf2_test_allocation_counter, tests/common).
vf2_add_catch_test(NAME vf2_boards_sim_alloc_tests SOURCES test_steady_state_alloc.cpp test_view_alloc.cpp
                   LIBS vf2::hil vf2_test_allocation_counter)
target_include_directories(vf2_boards_sim_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../boards_sim)
