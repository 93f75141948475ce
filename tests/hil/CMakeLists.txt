# The quick HIL subset (CI): every scenario of `vf2hil list` in its --quick variant, with reports and
# plots written under the build tree; exit 0 = every pass criterion held.
if(TARGET vf2hil)
  add_test(NAME "vf2hil: run --all --quick passes every scenario"
           COMMAND vf2hil run --all --quick --out ${CMAKE_CURRENT_BINARY_DIR}/hil-quick)
  # Well under 3 minutes on the CI machine; the timeout only catches a hang.
  set_tests_properties("vf2hil: run --all --quick passes every scenario" PROPERTIES TIMEOUT 600 LABELS hil)
  add_test(NAME "vf2hil: an unknown scenario is a usage error (2)"
           COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:vf2hil> "-DARGS=run;no-such-scenario" -DEXPECT=2
                   -P ${CMAKE_SOURCE_DIR}/tests/tools/expect_exit.cmake)
  add_test(NAME "vf2hil: list names table-4-1" COMMAND vf2hil list)
  set_tests_properties("vf2hil: list names table-4-1" PROPERTIES PASS_REGULAR_EXPRESSION "table-4-1")
endif()
if(TARGET vf2hil)
  # A folded multi-run figure scenario writes its merged CSV, report and the end-effector plots.
  add_test(NAME "vf2hil: fig-3-28-orientation writes telemetry, report and the end-effector plots"
           COMMAND ${CMAKE_COMMAND} -DVF2HIL=$<TARGET_FILE:vf2hil> -DNAME=fig-3-28-orientation
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fig-outputs "-DFILES=telemetry.csv;summary.json;report.md"
                   "-DPLOTS=ee_speed.png;ee_trajectory.png;ee_orientation.png;clearance.png"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_scenario_outputs.cmake)
  set_tests_properties("vf2hil: fig-3-28-orientation writes telemetry, report and the end-effector plots"
                       PROPERTIES TIMEOUT 300 LABELS hil)
endif()
