# Tests mirror the tree. Labels: unit, integration, hil (real SocketCAN, in the VM), cross.
add_subdirectory(unit)
add_subdirectory(hil)
if(SPINHOLD_GROUND)
  add_subdirectory(integration)
elseif(CMAKE_CROSSCOMPILING)
  add_subdirectory(integration/fswapp)  # the flight binary's command line, under the emulator
endif()
add_subdirectory(cross)
if(SPINHOLD_BENCH)
  add_subdirectory(bench)
endif()
