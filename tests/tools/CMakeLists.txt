# Command-line behaviour of the tools: exit codes, --help, and machine-readable output.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(VF2CTL $<TARGET_FILE:vf2ctl>)

# Catch2 names with ';' are split by catch_discover_tests into two failing CTests: none allowed.
add_test(NAME "tests: no Catch2 test name contains ';'"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.py ${CMAKE_SOURCE_DIR}/tests)

# tools/common itself: parse_command_line's exit codes, whole_number, the JSON number helpers.
vf2_add_catch_test(NAME vf2_tools_common_tests SOURCES test_tools_common.cpp LIBS vf2_tools_common)
# vf2ctl robot check-model's analysis: a planted wrong frame height / joint zero / sign is found.
vf2_add_catch_test(NAME vf2ctl_model_check_tests
                   SOURCES test_model_check.cpp ${CMAKE_SOURCE_DIR}/tools/vf2ctl/model_check.cpp LIBS vf2::core vf2::config)
target_include_directories(vf2ctl_model_check_tests PRIVATE ${CMAKE_SOURCE_DIR}/tools/vf2ctl)
# vf2ctl robot ping/state/jog/check-model against vf2hil mock-robot on a pty (the real serial path):
# a planted wrong frame height and joint zero found, the equal robot passing, the dead-man's release.
if(TARGET vf2hil)
  add_test(NAME "vf2ctl robot: commissioning against the mock controller on a pty"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_robot_commissioning.py ${VF2CTL}
                   $<TARGET_FILE:vf2hil> ${CMAKE_CURRENT_BINARY_DIR}/robot_commissioning)
  set_tests_properties("vf2ctl robot: commissioning against the mock controller on a pty" PROPERTIES TIMEOUT 600)
  # vf2ctl falcon against MockFalcon through FtdiMemoryLink (--device mock:…), and a Falcon button as the
  # dead-man of vf2ctl robot jog against vf2hil mock-robot on a pty.
  add_test(NAME "vf2ctl falcon: list, firmware, home, live, led, buttons, force and the jog dead-man against the mock Falcon"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_falcon_commissioning.py ${VF2CTL}
                   $<TARGET_FILE:vf2hil> ${CMAKE_CURRENT_BINARY_DIR}/falcon_commissioning)
  set_tests_properties("vf2ctl falcon: list, firmware, home, live, led, buttons, force and the jog dead-man against the mock Falcon"
                       PROPERTIES TIMEOUT 600)
  # docs/commissioning.md command by command against the mocks (the guide's own substitution table).
  if(TARGET vf2d AND TARGET vf2map)
    add_test(NAME "docs: commissioning.md walked command by command against the mocks"
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_commissioning_guide.py ${VF2CTL}
                     $<TARGET_FILE:vf2hil> $<TARGET_FILE:vf2d> ${CMAKE_SOURCE_DIR}/docs/commissioning.md
                     ${VF2_SOURCE_CONFIG_DIR} ${CMAKE_CURRENT_BINARY_DIR}/commissioning_guide ${PROJECT_VERSION}
                     $<TARGET_FILE:vf2map>)
    set_tests_properties("docs: commissioning.md walked command by command against the mocks" PROPERTIES TIMEOUT 900)
  endif()
  # vf2ctl estop watch/press-test against vf2hil mock-safety-node over a socketpair (no SocketCAN here).
  add_test(NAME "vf2ctl estop: watch and press-test against the mock safety node"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_estop_commissioning.py ${VF2CTL} $<TARGET_FILE:vf2hil>)
endif()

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

add_test(NAME "vf2ctl: validate accepts the shipped default" COMMAND vf2ctl validate ${VF2_SOURCE_CONFIG_DIR}/vm6083.toml)
add_test(NAME "vf2ctl: validate refuses a bad file with exit 1"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2CTL} "-DARGS=validate;${CMAKE_SOURCE_DIR}/tests/config/fixtures/out_of_range.toml"
                 -DEXPECT=1 "-DMATCH=key 'robot.frames\\[0\\].joint' = 9: out of range"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME "vf2ctl: show lists defaults" COMMAND vf2ctl show ${VF2_SOURCE_CONFIG_DIR}/vm6083.toml)
set_tests_properties("vf2ctl: show lists defaults" PROPERTIES PASS_REGULAR_EXPRESSION "robot.frames\\[0\\].alpha_deg +\\= 0   # default")
add_test(NAME "vf2ctl: diff of a file with itself is empty" COMMAND vf2ctl diff --json ${VF2_SOURCE_CONFIG_DIR}/vm6083.toml ${VF2_SOURCE_CONFIG_DIR}/vm6083.toml)
set_tests_properties("vf2ctl: diff of a file with itself is empty" PROPERTIES PASS_REGULAR_EXPRESSION "\"identical\": true")
# Every --json document of vf2ctl validate/show/diff and vf2map gen/import/info: parses, documented keys
# in order, paths with quotes, backslash, tab and UTF-8 intact (nlohmann::ordered_json writes them all).
if(TARGET vf2map)
  add_test(NAME "tools: --json documents of vf2ctl and vf2map parse and keep awkward strings intact"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_json_outputs.py ${VF2CTL} $<TARGET_FILE:vf2map>
                   ${VF2_SOURCE_CONFIG_DIR} ${CMAKE_SOURCE_DIR}/tests/config/fixtures ${CMAKE_CURRENT_BINARY_DIR}/json_outputs)
endif()
# The key reference is generated from the schema: the committed copy must match what the code says.
add_test(NAME "docs: core/config/REFERENCE.md matches the schema"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2CTL} -DDOC=${CMAKE_SOURCE_DIR}/core/config/REFERENCE.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.cmake)
if(TARGET vf2map)
  # #15 point 9: sign accepts exactly what validate accepts, for every shipped configuration.
  add_test(NAME "vf2ctl: sign accepts every shipped configuration validate accepts (unsigned, --key, --map)"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_sign_shipped.py ${VF2CTL} $<TARGET_FILE:vf2map>
                   ${VF2_SOURCE_CONFIG_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sign_shipped)
  # #22's table row by row, and #15 point 10's unit-mistake warnings, through the command lines.
  add_test(NAME "tools: every message of #22 reads as expected, unit-mistake warnings in validate and import"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_messages.py ${VF2CTL} $<TARGET_FILE:vf2map>
                   ${VF2_SOURCE_CONFIG_DIR} ${CMAKE_CURRENT_BINARY_DIR}/messages)
  # Every sub-command's --help and the READMEs' error paths: printable output, no spurious digits.
  set(VF2_HELP_TOOLS ${VF2CTL} $<TARGET_FILE:vf2map>)
  foreach(t vf2hil vf2d vf2bench)
    if(TARGET ${t})
      list(APPEND VF2_HELP_TOOLS $<TARGET_FILE:${t}>)
    endif()
  endforeach()
  # (Running it needs every tool built: `cmake --build` of the whole tree, as the suite does.)
  add_test(NAME "tools: every --help and README error path prints only printable text without spurious digits"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_help_outputs.py ${CMAKE_CURRENT_BINARY_DIR}/help_outputs
                   ${VF2_SOURCE_CONFIG_DIR} $<TARGET_FILE:vf2map> ${VF2_HELP_TOOLS})
endif()
