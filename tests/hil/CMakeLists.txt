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
                   "-DPLOTS=ee_speed.png;ee_trajectory.png;ee_orientation.png"
                   # no obstacle is in range of a field on its line: no flat clearance plot, the report says why
                   "-DNOT_WRITTEN=clearance.png"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_scenario_outputs.cmake)
  set_tests_properties("vf2hil: fig-3-28-orientation writes telemetry, report and the end-effector plots"
                       PROPERTIES TIMEOUT 300 LABELS hil)
endif()
if(TARGET vf2hil)
  # plot_run.py plots several run directories in one process (vf2hil run --all hands it every scenario's).
  add_test(NAME "vf2hil: plot_run.py plots several run directories in one process, naming an unreadable one"
           COMMAND ${CMAKE_COMMAND} -DMODE=several_dirs -DPLOT_RUN=${CMAKE_SOURCE_DIR}/tools/vf2hil/plots/plot_run.py
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/plot-several -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plots.cmake)
  set_tests_properties("vf2hil: plot_run.py plots several run directories in one process, naming an unreadable one"
                       PROPERTIES TIMEOUT 120 LABELS hil SKIP_REGULAR_EXPRESSION "python3-matplotlib missing: skipped")
  # Without matplotlib the plots are skipped with a message and the scenario's criteria alone decide.
  add_test(NAME "vf2hil: without matplotlib the plots are skipped and fig-4-15-kf still passes"
           COMMAND ${CMAKE_COMMAND} -DMODE=no_matplotlib -DVF2HIL=$<TARGET_FILE:vf2hil> -DNAME=fig-4-15-kf
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/no-matplotlib -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plots.cmake)
  set_tests_properties("vf2hil: without matplotlib the plots are skipped and fig-4-15-kf still passes"
                       PROPERTIES TIMEOUT 300 LABELS hil)
endif()
if(TARGET vf2hil)
  # A report that cannot be written (report.md → /dev/full) fails the scenario.
  add_test(NAME "vf2hil: fig-3-24-hole fails when its report.md cannot be written"
           COMMAND ${CMAKE_COMMAND} -DVF2HIL=$<TARGET_FILE:vf2hil> -DNAME=fig-3-24-hole
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report-unwritable -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report_unwritable.cmake)
  set_tests_properties("vf2hil: fig-3-24-hole fails when its report.md cannot be written"
                       PROPERTIES TIMEOUT 300 LABELS hil SKIP_REGULAR_EXPRESSION "no /dev/full: skipped")
endif()
