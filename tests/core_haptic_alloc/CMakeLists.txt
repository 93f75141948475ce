# Zero-allocation and determinism checks of the haptic core. Its own executable because it replaces
# the global operator new/delete with counting versions (vf2_test_allocation_counter, tests/common).
vf2_add_catch_test(NAME vf2_core_haptic_alloc_tests SOURCES test_haptic_alloc.cpp
                   LIBS vf2::core vf2_test_allocation_counter)
