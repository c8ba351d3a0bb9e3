# Simulator closed loop on the host: in process and in lockstep over the in-memory bus.
spinhold_gtest(test_sim_loop LABELS integration SOURCES test_sim_loop.cpp
  LIBS spinhold_simulator)
target_compile_definitions(test_sim_loop PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Zero transit against the anticipation floor from the truth (FF-15).
spinhold_gtest(test_zero_transit LABELS integration SOURCES test_zero_transit.cpp
  LIBS spinhold_simulator)
target_compile_definitions(test_zero_transit PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
