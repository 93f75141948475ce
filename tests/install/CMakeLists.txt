# cmake --install into a scratch prefix, then build and run an integrator's project against it.
add_test(NAME "install: find_package(vf2) gives vf2::core to an integrator"
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
          -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties("install: find_package(vf2) gives vf2::core to an integrator" PROPERTIES
  PASS_REGULAR_EXPRESSION "consumer printed: 992.1 0.0 760.4" TIMEOUT 600)
