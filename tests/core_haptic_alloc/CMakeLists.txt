# Zero-allocation and determinism checks of the haptic core. Its own executable because it replaces
# the global operator new/delete with counting versions (other test executables keep theirs).
vf2_add_catch_test(NAME vf2_core_haptic_alloc_tests SOURCES test_haptic_alloc.cpp LIBS vf2::core)
