# vf2hil_mutants — the mutation test's runner. The safety sources are compiled AGAIN here with
# VF2_MUTANTS (their numbered mutation points live); only this executable links them, ahead of the
# production libraries, whose copies of the same objects are then not pulled from the archives.
set(VF2_MUTATED_SOURCES
    ${PROJECT_SOURCE_DIR}/core/src/supervisor.cpp
    ${PROJECT_SOURCE_DIR}/drivers/estop_can/src/safety_io_node.cpp
    ${PROJECT_SOURCE_DIR}/drivers/denso/src/denso_link.cpp
    ${PROJECT_SOURCE_DIR}/drivers/falcon/src/falcon_device.cpp)
add_executable(vf2hil_mutants mutants.cpp ${VF2_MUTATED_SOURCES}
               ${PROJECT_SOURCE_DIR}/hil/src/faults_campaign.cpp ${PROJECT_SOURCE_DIR}/hil/src/faults_common.cpp)
target_compile_definitions(vf2hil_mutants PRIVATE VF2_MUTANTS=1)
target_link_libraries(vf2hil_mutants PRIVATE vf2::hil vf2_warnings)
