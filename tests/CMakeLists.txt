if(VF2_CORE_ONLY)
  add_subdirectory(core)   # the cross build: the pure core's tests only
else()
  vf2_add_child_directories()
endif()
