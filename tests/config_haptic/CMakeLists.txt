# [haptic], [workspace], [hfsc], [operator_model]: defaults, units, and one bad-value case per rule.
vf2_add_catch_test(NAME vf2_config_haptic_tests SOURCES test_haptic_config.cpp LIBS vf2::config)
