# tools/viewer: the MCAP writer read back by a reader we did not write (@mcap/core, npm, pinned in node/).
add_executable(vf2_mcap_sample mcap_sample.cpp)
target_link_libraries(vf2_mcap_sample PRIVATE vf2::viewer nlohmann_json::nlohmann_json vf2_warnings)
set(VF2_MCAP_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.sh $<TARGET_FILE:vf2_mcap_sample>)
# Each with zstd chunks (what vf2d and vf2hil write; decompressed by @foxglove/wasm-zstd) and uncompressed.
foreach(codec zstd none)
  add_test(NAME "viewer: MCAP (${codec} chunks) read back by @mcap/core (counts, contents, CRCs)"
           COMMAND ${VF2_MCAP_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/mcap-full-${codec} full ${codec})
  add_test(NAME "viewer: MCAP (${codec} chunks) cut by a power cut is recovered up to the cut (streaming reader)"
           COMMAND ${VF2_MCAP_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/mcap-cut-${codec} truncated ${codec})
  add_test(NAME "viewer: MCAP (${codec} chunks) negative control: one changed byte fails the check"
           COMMAND ${VF2_MCAP_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/mcap-corrupt-${codec} corrupt ${codec})
endforeach()
add_test(NAME "viewer: vf2d --record writes every channel to MCAP, read back by @mcap/core"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_recording.sh ${CMAKE_CURRENT_BINARY_DIR}/vf2d-record
                 $<TARGET_FILE:vf2d> --board sim --scenario ibeam-blast --quick --no-status --record run.mcap --out out)
vf2_add_catch_test(NAME vf2_viewer_tests SOURCES test_view_server.cpp LIBS vf2::viewer vf2::config)
# The Foxglove WebSocket protocol v1 and every refusal, checked by python3-websockets (Debian) and raw
# sockets against a running sim board (ibeam-blast --quick --realtime, stopped by the test).
add_test(NAME "viewer: Foxglove WebSocket protocol v1 frames and refusals (python3-websockets)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_protocol.py $<TARGET_FILE:vf2d> ${CMAKE_CURRENT_BINARY_DIR}/protocol)
set_tests_properties("viewer: Foxglove WebSocket protocol v1 frames and refusals (python3-websockets)" PROPERTIES TIMEOUT 300)
# The operator's page in headless Chromium (chromium, chromium-driver, python3-selenium): banner on the
# e-stop, a clearance bar per capsule, the robot moving between screenshots (kept in page/), frozen-view control.
add_test(NAME "viewer: the operator page in headless Chromium (banner on e-stop, bars, robot moves)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_page.py $<TARGET_FILE:vf2d> ${CMAKE_CURRENT_BINARY_DIR}/page)
set_tests_properties("viewer: the operator page in headless Chromium (banner on e-stop, bars, robot moves)" PROPERTIES TIMEOUT 300)
# A map swap reaching the viewers and the recording: a sim board whose map is swapped while a client
# (python3-websockets) watches; the recording read back by @mcap/core.
add_executable(vf2_view_map_swap map_swap_run.cpp)
target_link_libraries(vf2_view_map_swap PRIVATE vf2::viewer vf2::hil vf2_warnings)
add_test(NAME "viewer: a map swap reaches the viewers and the recording (the map re-sent, the log line)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_map_swap.py $<TARGET_FILE:vf2_view_map_swap> ${CMAKE_CURRENT_BINARY_DIR}/map-swap)
set_tests_properties("viewer: a map swap reaches the viewers and the recording (the map re-sent, the log line)" PROPERTIES TIMEOUT 300)
# Every `vf2hil run` writes view.mcap: one run's recording against its own tick count (summary.json).
add_test(NAME "viewer: vf2hil run writes view.mcap, read back by @mcap/core (counts per channel against the ticks, contents)"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_hil_mcap.sh ${CMAKE_CURRENT_BINARY_DIR}/hil-mcap $<TARGET_FILE:vf2hil> field-channel 92841)
set_tests_properties("viewer: vf2hil run writes view.mcap, read back by @mcap/core (counts per channel against the ticks, contents)" PROPERTIES TIMEOUT 300)
# The shipped Foxglove/Lichtblick layout against Lichtblick's panel types and the topics vf2d really serves.
add_test(NAME "viewer: the Foxglove layout file (shape, panel types, topics and message paths against the live server)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py $<TARGET_FILE:vf2d>
                 ${CMAKE_SOURCE_DIR}/tools/viewer/layouts/vf2-operator.json ${CMAKE_CURRENT_BINARY_DIR}/layout)
set_tests_properties("viewer: the Foxglove layout file (shape, panel types, topics and message paths against the live server)" PROPERTIES TIMEOUT 300)
# The README's measured figures are those of the results files (tools/vf2bench/results/viewer-*.json).
add_test(NAME "viewer: the README's measured figures are those of the results files"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/viewer/results_table.py ${CMAKE_SOURCE_DIR}/tools/vf2bench/results
                 ${CMAKE_SOURCE_DIR}/tools/viewer/README.md)
# Issue 20: coverage and restricted surfaces in the recording (vf2hil coverage-raster and restricted-panel
# --quick, about 15 s wall each here) and on the operator page in headless Chromium (the same two scenarios
# at 1 kHz of wall time, stopped once the colours are seen: about 40 s).
add_test(NAME "viewer: coverage and restricted points in view.mcap, read back by @mcap/core (pictures, classes, state)"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_hil_coverage_mcap.sh ${CMAKE_CURRENT_BINARY_DIR}/hil-coverage-mcap $<TARGET_FILE:vf2hil>)
set_tests_properties("viewer: coverage and restricted points in view.mcap, read back by @mcap/core (pictures, classes, state)" PROPERTIES TIMEOUT 300)
add_test(NAME "viewer: the operator page in headless Chromium shows coverage colours changing and restricted points"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_coverage_page.py $<TARGET_FILE:vf2d> ${CMAKE_CURRENT_BINARY_DIR}/coverage-page)
set_tests_properties("viewer: the operator page in headless Chromium shows coverage colours changing and restricted points" PROPERTIES TIMEOUT 300)
