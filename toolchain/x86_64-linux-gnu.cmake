# Native build on the x86_64 control PC (Debian 12). The compiler can be overridden with
# -DCMAKE_CXX_COMPILER=clang++ (the `clang` preset does).
set(CMAKE_SYSTEM_PROCESSOR x86_64)
if(NOT CMAKE_CXX_COMPILER)
  set(CMAKE_CXX_COMPILER g++)
endif()
