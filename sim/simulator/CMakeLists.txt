# The simulator: truth plant in closed loop with the flight software (over CAN or in process).
add_library(spinhold_simulator STATIC
  rng.cpp thrusters.cpp record.cpp reference.cpp stats.cpp truth.cpp
  link.cpp faults.cpp simulator.cpp replay.cpp session.cpp)
target_include_directories(spinhold_simulator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_simulator PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  spinhold_plant spinhold_scenario spinhold_fsw_can spinhold_candump spinhold_fsw_task spinhold_bsp)
spinhold_warnings(spinhold_simulator)
