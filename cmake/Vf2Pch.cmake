# Precompiled headers: the build's cost is mostly parsing four big header libraries again in every
# translation unit (measured with g++ 12 -O2 -g, one TU including only the header: CLI11 9.7 s, toml++ 3.4 s,
# Eigen/Dense 2.0 s, Catch2 1.3 s; ~200 TUs). One precompiled header per target pays that once.
# VF2_PCH=OFF builds without them (e.g. to check that every file includes what it uses; clang-tidy).
option(VF2_PCH "Use precompiled headers for the heavy header-only libraries" ON)

# g++ 12 loses the "in a system header" mark of code that comes from a precompiled header, so its known
# middle-end false positives inside libstdc++ reach -Werror: -Warray-bounds in std::string (GCC PR 105651
# and relatives: memcpy in char_traits.h "out of the bounds [0, 32]") and -Wmaybe-uninitialized in
# std::function inside std::regex (-O1, the asan preset). Targets with a PCH drop those two on g++ < 13;
# the clang build, VF2_PCH=OFF builds and the sanitizer stages of CI (real checks at run time) cover them.
set(VF2_PCH_WARNING_OPTIONS "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(VF2_PCH_WARNING_OPTIONS -Wno-array-bounds -Wno-maybe-uninitialized)
endif()

# vf2_precompile(TARGET t HEADERS <h>...): t's own precompiled header.
function(vf2_precompile)
  cmake_parse_arguments(P "" "TARGET" "HEADERS" ${ARGN})
  if(VF2_PCH AND TARGET ${P_TARGET})
    target_precompile_headers(${P_TARGET} PRIVATE ${P_HEADERS})
    target_compile_options(${P_TARGET} PRIVATE ${VF2_PCH_WARNING_OPTIONS})
  endif()
endfunction()

# vf2_apply_precompiled_headers(): called once from the top-level CMakeLists.txt after every target exists,
# so the list of who-parses-what lives in one place.
function(vf2_apply_precompiled_headers)
  vf2_precompile(TARGET vf2_core HEADERS <Eigen/Dense> <Eigen/Geometry> <array> <cmath>)
  foreach(tool vf2ctl vf2hil vf2map vf2d)
    vf2_precompile(TARGET ${tool} HEADERS <CLI/CLI.hpp> <Eigen/Dense> <string> <vector>)
  endforeach()
endfunction()
