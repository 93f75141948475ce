# The reliability campaign's tests: regression replays of the seeds `vf2hil faults` / `adversarial` found
# violations with (Catch2, compiled against the campaign's own sources), and the campaign commands
# themselves as CTests (quick variants; the soak for 60 s in real time).
set(VF2HIL_DIR ${PROJECT_SOURCE_DIR}/tools/vf2hil)
vf2_add_catch_test(NAME vf2_hil_faults_tests
  SOURCES test_fault_replays.cpp ${VF2HIL_DIR}/faults_campaign.cpp ${VF2HIL_DIR}/faults_common.cpp
  LIBS vf2::boards_sim)
target_include_directories(vf2_hil_faults_tests PRIVATE ${VF2HIL_DIR})

add_test(NAME vf2hil_faults_quick COMMAND vf2hil faults --quick --out ${CMAKE_CURRENT_BINARY_DIR}/faults-quick)
set_tests_properties(vf2hil_faults_quick PROPERTIES TIMEOUT 900)
add_test(NAME vf2hil_adversarial_20 COMMAND vf2hil adversarial --runs 20 --out ${CMAKE_CURRENT_BINARY_DIR}/adversarial-20)
set_tests_properties(vf2hil_adversarial_20 PROPERTIES TIMEOUT 900)
add_test(NAME vf2hil_soak_60s COMMAND vf2hil soak --seconds 60 --out ${CMAKE_CURRENT_BINARY_DIR}/soak-60)
set_tests_properties(vf2hil_soak_60s PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)  # real time: alone on the machine
