# Regression test of the fuzz targets (tests/fuzz/README.md): feeds every file of tests/fuzz/regressions/<target>/
# and of the seed corpora tests/fuzz/corpus/<target>/ to the same entry logic the libFuzzer target runs
# (tests/fuzz/include/vf2/fuzz/<target>.hpp). Part of the normal build, any compiler.
vf2_add_catch_test(NAME vf2_fuzz_regressions_tests SOURCES test_fuzz_regressions.cpp test_toml_depth.cpp
                   LIBS vf2::hal vf2::mocks vf2::drivers_estop_can vf2::config vf2::board_common)
target_include_directories(vf2_fuzz_regressions_tests PRIVATE "${CMAKE_SOURCE_DIR}/tests/fuzz/include")
target_compile_definitions(vf2_fuzz_regressions_tests PRIVATE VF2_FUZZ_DIR="${CMAKE_SOURCE_DIR}/tests/fuzz")
