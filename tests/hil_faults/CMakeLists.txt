# The reliability campaign's tests: regression replays of the seeds `vf2hil faults` / `adversarial` found
# violations with (Catch2, against the campaigns of vf2::hil), and the campaign commands
# themselves as CTests (quick variants; the soak for 60 s in real time).
vf2_add_catch_test(NAME vf2_hil_faults_tests SOURCES test_fault_replays.cpp test_adversarial.cpp LIBS vf2::hil vf2_test_support)
target_compile_definitions(vf2_hil_faults_tests PRIVATE VF2_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_test(NAME vf2hil_faults_quick COMMAND vf2hil faults --quick --out ${CMAKE_CURRENT_BINARY_DIR}/faults-quick)
set_tests_properties(vf2hil_faults_quick PROPERTIES TIMEOUT 900)
# 20 seeds: every attacker (seed mod 10) twice, with the validated config/sim.toml.
add_test(NAME vf2hil_adversarial_20 COMMAND vf2hil adversarial --runs 20 --out ${CMAKE_CURRENT_BINARY_DIR}/adversarial-20)
set_tests_properties(vf2hil_adversarial_20 PROPERTIES TIMEOUT 900)
# The (4.36)-violating example is refused by the validator before any world is built: exit 3, the rule
# named, and no run directory (no telemetry: nothing moved).
add_test(NAME vf2hil_adversarial_refuses_violates_4_36
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:vf2hil>
          "-DARGS=adversarial;--runs;5;--config;${PROJECT_SOURCE_DIR}/config/examples/violates_4_36.toml;--out;${CMAKE_CURRENT_BINARY_DIR}/adversarial-refused"
          -DEXPECT=3 "-DMATCH=REFUSED — no run started, nothing moved.*vf2\\.k_f_n.*\\(4\\.36\\)"
          -DNO_PATH=${CMAKE_CURRENT_BINARY_DIR}/adversarial-refused
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
# --budget-advisory: this project's VMs stall a SCHED_FIFO thread for up to tens of ms even when idle (4 of 59
# windows over the budget in an idle CI run); memory growth, intrusions and lost telemetry still fail it here.
add_test(NAME vf2hil_soak_60s COMMAND vf2hil soak --seconds 60 --budget-advisory --out ${CMAKE_CURRENT_BINARY_DIR}/soak-60)
set_tests_properties(vf2hil_soak_60s PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)  # real time: alone on the machine
# The mutation test at CI size (25 seeds per mutant, a few minutes): every broken variant of the
# supervisor, the gates and the drivers' fail-safe paths must be killed by the fault campaign, or be a
# documented equivalent mutant (tools/vf2hil/RELIABILITY.md, "Mutation testing"); exit 1 otherwise.
add_test(NAME vf2hil_mutants_quick COMMAND vf2hil mutants --quick --json --out ${CMAKE_CURRENT_BINARY_DIR}/mutants-quick)
set_tests_properties(vf2hil_mutants_quick PROPERTIES TIMEOUT 1800)
# Invariant 5 exercised (issue 20): a restricted panel under the deck where the operator's stream goes; the
# interlock keeps the valve shut near it (the run passes) — and with the interlock off the invariant fires.
add_test(NAME vf2hil_faults_restricted_panel
         COMMAND vf2hil faults --runs 10 --restricted-panel --out ${CMAKE_CURRENT_BINARY_DIR}/faults-restricted)
set_tests_properties(vf2hil_faults_restricted_panel PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "closest stream with the valve open on its wire [0-9.]+ mm.*violations: 0")
add_test(NAME vf2hil_faults_restricted_panel_negative_control
         COMMAND vf2hil faults --runs 2 --restricted-panel --no-interlock --out ${CMAKE_CURRENT_BINARY_DIR}/faults-restricted-nc)
set_tests_properties(vf2hil_faults_restricted_panel_negative_control PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "blast valve enabled on the wire with the stream [0-9.]+ mm from a restricted point")
