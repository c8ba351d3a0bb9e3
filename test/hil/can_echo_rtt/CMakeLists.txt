# Bare SocketCAN echo round trip on vcan0: behaviour asserted, figures to JSON (docs/hil.md).
find_package(Threads REQUIRED)
add_library(spinhold_hil_echo STATIC echo.cpp)
target_include_directories(spinhold_hil_echo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_hil_echo PUBLIC Threads::Threads)
spinhold_warnings(spinhold_hil_echo)

spinhold_gtest(test_can_echo_rtt LABELS hil SOURCES test_can_echo_rtt.cpp LIBS spinhold_hil_echo)
target_compile_definitions(test_can_echo_rtt PRIVATE
  SPINHOLD_HIL_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
