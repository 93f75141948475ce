# [capsules], [platform], [vf2], [map]: defaults, a full document, and one case per kind of bad value.
vf2_add_catch_test(NAME vf2_config_field_tests SOURCES test_field_config.cpp LIBS vf2::config)
