# Command-line behaviour of the tools: exit codes, --help, and machine-readable output.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(VF2CTL $<TARGET_FILE:vf2ctl>)

add_test(NAME "vf2ctl: kin fk prints the thesis pose as JSON"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_kin_fk.py ${VF2CTL} ${VF2_SOURCE_CONFIG_DIR}/vm6083.toml)
add_test(NAME "vf2ctl: kin fk --help exits 0" COMMAND vf2ctl kin fk --help)
set_tests_properties("vf2ctl: kin fk --help exits 0" PROPERTIES PASS_REGULAR_EXPRESSION "q1 … q6 in degrees")
add_test(NAME "vf2ctl: kin fk with too few joints is a usage error (2)"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2CTL} "-DARGS=kin;fk;0;0;0" -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME "vf2ctl: kin fk with an unreadable config fails (1)"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2CTL} "-DARGS=kin;fk;--config;/nonexistent/vf2.toml;0;0;0;0;0;0;100"
                 -DEXPECT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME "vf2ctl: kin fk with a bad config fails (1)"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2CTL}
                 "-DARGS=kin;fk;--config;${CMAKE_SOURCE_DIR}/tests/config/fixtures/wrong_type.toml;0;0;0;0;0;0;100"
                 -DEXPECT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME "vf2ctl: an unknown command is a usage error (2)"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2CTL} "-DARGS=frobnicate" -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
