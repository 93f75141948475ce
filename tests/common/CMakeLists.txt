# Test support shared by several test executables.
#
# vf2_test_allocation_counter: the counting global operator new/delete (vf2/testing/allocation_counter.hpp).
# An OBJECT library, not a static one: an archive member is only linked when something refers to it,
# and a replacement operator new must be in the executable whether or not the test calls the counter.
# Test folders link it by name in vf2_add_catch_test(... LIBS vf2_test_allocation_counter); CMake
# resolves the name at generate time, so it does not matter that some of them are added before this one.
add_library(vf2_test_allocation_counter OBJECT src/allocation_counter.cpp)
target_include_directories(vf2_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vf2_test_allocation_counter PRIVATE vf2::warnings)

# vf2_test_support: header-only helpers (vf2/testing/read_file.hpp: a fixture file as one string;
# vf2/testing/scratch_path.hpp: a per-process scratch file name, removed at exit).
add_library(vf2_test_support INTERFACE)
target_include_directories(vf2_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The counter's own specification: every replaced form counts, the windows see what they should.
find_package(Threads REQUIRED)
vf2_add_catch_test(NAME vf2_test_common_tests SOURCES test_allocation_counter.cpp
                   LIBS vf2_test_allocation_counter Threads::Threads)
