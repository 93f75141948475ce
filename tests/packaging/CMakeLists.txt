# The Debian packages (cmake/Vf2Package.cmake) and the programs' --version (cmake/Vf2Version.cmake).
if(CMAKE_CROSSCOMPILING OR VF2_CORE_ONLY)
  return()
endif()
foreach(prog vf2d vf2ctl)
  add_test(NAME "${prog} --version: version, commit, build type" COMMAND ${prog} --version)
  set_tests_properties("${prog} --version: version, commit, build type" PROPERTIES
    PASS_REGULAR_EXPRESSION "^${prog} ${PROJECT_VERSION} \\(commit ([0-9a-f]+(-dirty)?|unknown), ${CMAKE_BUILD_TYPE}\\)\n$")
endforeach()
# cpack -G DEB, then the packages' control data, contents and maintainer scripts, then the vf2 package
# unpacked into a scratch root (dpkg -x) runs the main job. Needs dpkg-deb and dpkg-shlibdeps (dpkg-dev).
add_test(NAME "packages: vf2 and vf2-dev .deb contents, maintainer scripts, the main job from the unpacked package"
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
          -DVERSION=${PROJECT_VERSION} -DSCRIPTS=${PROJECT_SOURCE_DIR}/cmake/packaging
          -DVF2D=$<TARGET_FILE:vf2d> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_packages.cmake)
set_tests_properties("packages: vf2 and vf2-dev .deb contents, maintainer scripts, the main job from the unpacked package"
  PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
