# vf2::hil — the hardware-in-the-loop experiments, one layer above the boards: the thesis's scenarios
# (scenario_*.cpp, registered in scenario.cpp), the world they run in (sim_world: the sim board, the map,
# the control task, telemetry, the lockstep runner, a per-tick script), and the campaigns (faults_*.cpp:
# the fault campaign, the adversarial operators). vf2hil and `vf2d --board sim --scenario` run them.
vf2_glob_library(NAME vf2_hil EXPORT_NAME hil PUBLIC vf2::boards_sim PRIVATE vf2::version)  # summary.json names the build
# The fault campaign's configuration reader finds the shipped configs in the source tree or installed.
target_compile_definitions(vf2_hil PRIVATE VF2HIL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                                           VF2HIL_INSTALLED_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vf2/config")
