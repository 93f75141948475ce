# vf2::runtime — the controller application both boards run: the 1 kHz control task composing the
# devices (through hal/ interfaces), the safety supervisor, the haptic loop, VF² and PathFollow.
vf2_glob_library(NAME vf2_runtime EXPORT_NAME runtime PUBLIC vf2::core vf2::config vf2::hal vf2::rtos)
