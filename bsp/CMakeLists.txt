# Board support: the only door to the operating system.
# Built with the flight rules (no exceptions, no RTTI): the flight task links it.
add_library(spinhold_bsp STATIC clock.cpp realtime.cpp socketcan.cpp memory_bus.cpp file.cpp stop.cpp options.cpp
  checkpoint_store.cpp)
target_include_directories(spinhold_bsp PUBLIC ${PROJECT_SOURCE_DIR})
spinhold_warnings(spinhold_bsp)
spinhold_flight_rules(spinhold_bsp)
