add_subdirectory(fsw)
if(SPINHOLD_GROUND)
  add_subdirectory(sim)
endif()
