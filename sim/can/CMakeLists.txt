# candump log lines (docs/sdd/can.md, CAN-2x): the simulator's bus log, replay, HIL tests.
# Pure C++, built in every build (the HIL tests use it).
add_library(spinhold_candump STATIC candump.cpp)
target_include_directories(spinhold_candump PUBLIC ${PROJECT_SOURCE_DIR})
spinhold_warnings(spinhold_candump)
