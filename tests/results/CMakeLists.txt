# The README's "Measured" section and the results files it is written from (issue 16: figures from results, not by
# hand). Three checks: the section agrees with the files (and the check fails on a changed figure, a typed line, a
# changed results file: negative controls); the main job's committed summary.json is what the code does now.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME "README: the Measured section is written from the results files"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/scripts/readme_figures.py --check ${CMAKE_SOURCE_DIR}/README.md)
add_test(NAME "README: the figures check fails on a changed figure, a typed line and a changed results file"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_figures.py ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/negative)
if(TARGET vf2d)
  add_test(NAME "results: the main job's committed summary.json is what vf2d does now"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_results_fresh.py $<TARGET_FILE:vf2d>
                   ${CMAKE_SOURCE_DIR}/tools/vf2hil/results/main-job ${CMAKE_CURRENT_BINARY_DIR}/main-job)
  set_tests_properties("results: the main job's committed summary.json is what vf2d does now" PROPERTIES TIMEOUT 900)
endif()
