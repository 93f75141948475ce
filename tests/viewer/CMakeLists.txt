# tools/viewer: the MCAP writer read back by a reader we did not write (@mcap/core, npm, pinned in node/).
add_executable(vf2_mcap_sample mcap_sample.cpp)
target_link_libraries(vf2_mcap_sample PRIVATE vf2::viewer nlohmann_json::nlohmann_json vf2_warnings)
set(VF2_MCAP_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.sh $<TARGET_FILE:vf2_mcap_sample>)
add_test(NAME "viewer: MCAP read back by @mcap/core (counts, contents, CRCs)"
         COMMAND ${VF2_MCAP_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/mcap-full full)
add_test(NAME "viewer: MCAP cut by a power cut is recovered up to the cut (streaming reader)"
         COMMAND ${VF2_MCAP_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/mcap-cut truncated)
add_test(NAME "viewer: MCAP negative control: one changed byte fails the check"
         COMMAND ${VF2_MCAP_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/mcap-corrupt corrupt)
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
