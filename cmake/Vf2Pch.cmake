# Precompiled headers for the big header libraries (g++ 12 -O2 -g, a TU including only the header: CLI11
# 9.7 s, toml++ 3.4 s, Eigen/Dense 2.0 s, Catch2 1.3 s). One precompiled header per target parses them once.
# OFF by default: with g++ 12 a precompiled header makes libstdc++'s code lose its "system header" mark, so
# g++ 12's middle-end false positives inside std::string / std::function (-Warray-bounds,
# -Wstringop-overflow, -Wmaybe-uninitialized, found one after another) reach -Werror in ordinary code, and
# the gain measured here was small (one vf2ctl TU 15.9 → 11.1 s CPU, another 17.9 → 16.8 s: code
# generation at -O2 -g dominates, not parsing). With clang, or g++ ≥ 13, -DVF2_PCH=ON is worth a try.
option(VF2_PCH "Use precompiled headers for the heavy header-only libraries" OFF)

# g++ 12 loses the "in a system header" mark of code that comes from a precompiled header, so its known
# middle-end false positives inside libstdc++ reach -Werror: -Warray-bounds in std::string (GCC PR 105651
# and relatives: memcpy in char_traits.h "out of the bounds [0, 32]") -Wstringop-overflow likewise, and
# -Wmaybe-uninitialized in std::function inside std::regex (-O1). Targets with a PCH drop those on g++ < 13;
# the clang build, VF2_PCH=OFF builds and the sanitizer stages of CI (real checks at run time) cover them.
set(VF2_PCH_WARNING_OPTIONS "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(VF2_PCH_WARNING_OPTIONS -Wno-array-bounds -Wno-stringop-overflow -Wno-maybe-uninitialized)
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
