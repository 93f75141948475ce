# vf2::hal — the interfaces the runtime talks to (haptic device, robot link, safety I/O, byte stream,
# CAN channel, clock) and the pure wire-protocol codecs shared by the real drivers and the mocks.
vf2_glob_library(NAME vf2_hal EXPORT_NAME hal PUBLIC vf2::core)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/mocks/CMakeLists.txt")
  add_subdirectory(mocks)
endif()
