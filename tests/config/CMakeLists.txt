# Configuration loading: the shipped default, one fixture per error kind with its exact message.
vf2_add_catch_test(NAME vf2_config_tests SOURCES test_robot_config.cpp test_path_file.cpp LIBS vf2::config vf2_test_support)
target_compile_definitions(vf2_config_tests PRIVATE
  VF2_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures" VF2_CONFIG_DIR="${VF2_SOURCE_CONFIG_DIR}")
