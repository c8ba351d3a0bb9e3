# Tests mirror the tree. Labels: unit, integration, hil (real SocketCAN, in the VM), cross.
add_subdirectory(unit)
add_subdirectory(hil)
if(SPINHOLD_GROUND)
  add_subdirectory(integration)
endif()
add_subdirectory(cross)
