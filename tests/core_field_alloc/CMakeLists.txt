# Zero allocations after init: counts every operator new across ≥ 10,000 controller ticks. Its own
# executable because it replaces the global operator new (vf2_test_allocation_counter, tests/common).
vf2_add_catch_test(NAME vf2_core_field_alloc_tests SOURCES test_field_alloc.cpp
                   LIBS vf2::core vf2_test_allocation_counter)
