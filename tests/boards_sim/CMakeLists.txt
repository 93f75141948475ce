# Lockstep hardware-in-the-loop tests of the whole controller on the sim board: the real drivers, the
# mocks, the supervisor, the haptic loop and VF², with faults injected at the devices.
vf2_add_catch_test(NAME vf2_boards_sim_tests SOURCES test_sim_faults.cpp test_main_job.cpp test_sim_telemetry.cpp test_fig_scenarios.cpp
  test_wire_reaction.cpp test_overrun_budget.cpp test_config_valid.cpp test_enable_switch.cpp test_oscillation.cpp test_summary_pairs.cpp
  test_teleop_modes.cpp test_teleop_scenarios.cpp test_stylus_protocol.cpp
  test_negative_controls.cpp LIBS vf2::hil vf2_test_support)
# restricted-panel (issue 20) and its negative controls: an executable of its own.
vf2_add_catch_test(NAME vf2_restricted_panel_tests SOURCES test_restricted_panel.cpp LIBS vf2::hil vf2_test_support)
# coverage-raster (issue 20) and its negative control: an executable of its own (two quick runs).
vf2_add_catch_test(NAME vf2_coverage_raster_tests SOURCES test_coverage_raster.cpp LIBS vf2::hil vf2_test_support)
