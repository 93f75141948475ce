# The cross-section validation rules (core/config/src/validate.cpp): one failing fixture per rule with
# its exact message; the shipped configurations; the technician's walkthrough (README) as a shell test.
vf2_add_catch_test(NAME vf2_config_validate_tests SOURCES test_validate.cpp test_messages.cpp LIBS vf2::config vf2_test_support)
target_compile_definitions(vf2_config_validate_tests PRIVATE
  VF2_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures" VF2_CONFIG_DIR="${VF2_SOURCE_CONFIG_DIR}")

set(VF2CTL $<TARGET_FILE:vf2ctl>)
set(VF2MAP $<TARGET_FILE:vf2map>)
set(EXPECT ${CMAKE_SOURCE_DIR}/tests/tools/expect_exit.cmake)

add_test(NAME "config: config/sim.toml passes vf2ctl validate" COMMAND vf2ctl validate ${VF2_SOURCE_CONFIG_DIR}/sim.toml)
add_test(NAME "config: config/bridge_pc.toml passes vf2ctl validate"
         COMMAND vf2ctl validate ${VF2_SOURCE_CONFIG_DIR}/bridge_pc.toml)
add_test(NAME "config: config/examples/violates_4_36.toml is refused (exit 1, the 4.36 message)"
         COMMAND ${CMAKE_COMMAND} -DCMD=${VF2CTL} "-DARGS=validate;${VF2_SOURCE_CONFIG_DIR}/examples/violates_4_36.toml"
                 -DEXPECT=1 "-DMATCH=key 'vf2.k_f_n' = 4.0: violates the no-penetration constraint \\(4.36\\)"
                 -P ${EXPECT})

add_test(NAME "vf2map: gen writes the bridge scene and info reads it back"
         COMMAND sh -c "rm -f \"$1\" && \"$2\" gen --points 5000 --seed 7 --out \"$1\" && \"$2\" info \"$1\""
                 sh ${CMAKE_CURRENT_BINARY_DIR}/gen_test.vf2map ${VF2MAP})
set_tests_properties("vf2map: gen writes the bridge scene and info reads it back" PROPERTIES
  PASS_REGULAR_EXPRESSION "points +5000")
add_test(NAME "vf2map: gen is deterministic (same seed, same hash)"
         COMMAND sh -c "\"$2\" gen --force --points 2000 --seed 3 --out \"$1.a\" >/dev/null && \"$2\" gen --force --points 2000 --seed 3 --out \"$1.b\" >/dev/null && cmp \"$1.a\" \"$1.b\""
                 sh ${CMAKE_CURRENT_BINARY_DIR}/gen_det ${VF2MAP})
add_test(NAME "vf2map: gen refuses to overwrite without --force (exit 1)"
         COMMAND sh -c "\"$2\" gen --points 10 --out \"$1\" --force >/dev/null; \"$2\" gen --points 10 --out \"$1\"; test $? -eq 1"
                 sh ${CMAKE_CURRENT_BINARY_DIR}/gen_force.vf2map ${VF2MAP})

add_test(NAME "vf2ctl: clearance at the thesis pose against the bridge scene, validate against a map"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/clearance.sh ${VF2CTL} ${VF2MAP} ${CMAKE_CURRENT_BINARY_DIR}/clearance)
add_test(NAME "walkthrough: core/config/README.md from a fresh PC to an active signed configuration"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/walkthrough.sh ${VF2CTL} ${VF2MAP} ${VF2_SOURCE_CONFIG_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/walkthrough)

add_test(NAME "vf2map: material classes (gen with a restricted panel, classify, labelled PCD import, bad label)"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/classes.sh ${VF2MAP} ${CMAKE_CURRENT_BINARY_DIR}/classes)
set_tests_properties("vf2map: material classes (gen with a restricted panel, classify, labelled PCD import, bad label)"
                     PROPERTIES PASS_REGULAR_EXPRESSION "^ok")
