# How vf2hil plots (tools/vf2hil/plots/plot_run.py, cmd_run.cpp).
#   cmake -DMODE=several_dirs -DPLOT_RUN=plot_run.py -DOUT=dir -P check_plots.cmake
#     plot_run.py given three run directories in one process: the two with a readable telemetry.csv get
#     their PNGs, the one without is named on stderr, exit 1; no directory at all is a usage error (2).
#     A fourth directory whose force is 0 throughout (and an old haptic_force.png in it) gets no flat
#     plot: the old PNG is removed and its report.md says why ("## Plots not written").
#     Needs /usr/bin/python3 with matplotlib (else it says so: the test is marked skipped).
#   cmake -DMODE=no_matplotlib -DVF2HIL=prog -DNAME=scenario -DOUT=dir -P check_plots.cmake
#     `vf2hil run NAME --quick` with matplotlib hidden (PYTHONPATH shadows it with a package that fails
#     to import): the plots are skipped with the message, no PNG is written, the exit code is the
#     scenario's criteria alone (0).
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
if(MODE STREQUAL "several_dirs")
  execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
  if(NOT no_matplotlib EQUAL 0)
    message(STATUS "python3-matplotlib missing: skipped")
    return()
  endif()
  # A SimWorld-like CSV (a run named vNNmm_s, ee_speed) and a haptic one (force_haptic_*), 3 ticks each.
  file(MAKE_DIRECTORY "${OUT}/sim" "${OUT}/haptic" "${OUT}/no_csv")
  file(WRITE "${OUT}/sim/telemetry.csv" "run,time_ns,ee_speed\nv15mm_s,0,0.0\nv15mm_s,1000000,0.014\nv15mm_s,2000000,0.016\n")
  file(WRITE "${OUT}/haptic/telemetry.csv"
       "time_ns,force_haptic_x,force_haptic_y,force_haptic_z\n0,0,0,0\n1000000,1,2,2\n2000000,3,0,4\n")
  file(MAKE_DIRECTORY "${OUT}/flat")
  file(WRITE "${OUT}/flat/telemetry.csv"
       "time_ns,force_haptic_x,force_haptic_y,force_haptic_z\n0,0,0,0\n1000000,0,0,0\n2000000,0,0,0\n")
  file(WRITE "${OUT}/flat/report.md" "# flat\n")
  file(WRITE "${OUT}/flat/haptic_force.png" "an older run's plot")
  execute_process(COMMAND /usr/bin/python3 ${PLOT_RUN} ${OUT}/sim ${OUT}/no_csv ${OUT}/haptic ${OUT}/flat
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "plot_run.py with an unreadable directory: expected exit 1, got ${rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT err MATCHES "no_csv/telemetry.csv")
    message(FATAL_ERROR "the unreadable directory is not named on stderr\nstderr: ${err}")
  endif()
  foreach(f IN ITEMS sim/ee_speed.png haptic/haptic_force.png)
    if(NOT EXISTS "${OUT}/${f}")
      message(FATAL_ERROR "${f} was not written\nstdout: ${out}\nstderr: ${err}")
    endif()
  endforeach()
  file(READ "${OUT}/flat/report.md" flat_report)
  if(EXISTS "${OUT}/flat/haptic_force.png" OR NOT flat_report MATCHES "## Plots not written\n\n- haptic_force.png: no haptic force"
     OR NOT out MATCHES "flat/haptic_force.png: not written")
    message(FATAL_ERROR "a flat force was plotted, or its absence not explained\nreport.md: ${flat_report}\nstdout: ${out}")
  endif()
  execute_process(COMMAND /usr/bin/python3 ${PLOT_RUN} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "plot_run.py without a directory: expected exit 2 (usage), got ${rc}")
  endif()
  message(STATUS "two directories plotted in one process, the third named, the fourth's flat plot left out and explained; usage error without one")
elseif(MODE STREQUAL "no_matplotlib")
  file(WRITE "${OUT}/shadow/matplotlib/__init__.py" "raise ImportError('matplotlib hidden by tests/hil/check_plots.cmake')\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${OUT}/shadow" ${VF2HIL} run ${NAME} --quick --out ${OUT}/runs
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "vf2hil run ${NAME} --quick without matplotlib exited ${rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT out MATCHES "plots: skipped \\(/usr/bin/python3 cannot import matplotlib")
    message(FATAL_ERROR "no 'plots: skipped' message\nstdout: ${out}\nstderr: ${err}")
  endif()
  file(GLOB pngs "${OUT}/runs/${NAME}/*.png")
  if(pngs OR NOT EXISTS "${OUT}/runs/${NAME}/report.md")
    message(FATAL_ERROR "expected report.md and no PNG in ${OUT}/runs/${NAME}; PNGs: ${pngs}")
  endif()
  message(STATUS "${NAME} passed with its plots skipped")
else()
  message(FATAL_ERROR "MODE must be several_dirs or no_matplotlib (got '${MODE}')")
endif()
