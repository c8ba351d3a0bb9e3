# Bare SocketCAN echo round trip on vcan0: behaviour asserted, figures to JSON (docs/hil.md).
find_package(Threads REQUIRED)
add_library(spinhold_hil_echo STATIC echo.cpp)
target_include_directories(spinhold_hil_echo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_hil_echo PUBLIC Threads::Threads)
spinhold_warnings(spinhold_hil_echo)

spinhold_gtest(test_can_echo_rtt LABELS hil SOURCES test_can_echo_rtt.cpp LIBS spinhold_hil_echo)
target_compile_definitions(test_can_echo_rtt PRIVATE
  SPINHOLD_HIL_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# HIL-06: a test comparing itself with the bare echo of the same run declares
# FIXTURES_REQUIRED hil_echo_baseline and reads ${SPINHOLD_HIL_ECHO_JSON}. The echo tests run
# alone (RUN_SERIAL) so their figures are not disturbed. Set after discovery (PRE_TEST).
set(SPINHOLD_HIL_ECHO_JSON ${CMAKE_CURRENT_BINARY_DIR}/can_echo_rtt_classic.json
    CACHE INTERNAL "bare CAN_RAW echo round-trip figures (classic frames) of the hil run")
set(_echo_fixture ${CMAKE_CURRENT_BINARY_DIR}/echo_fixture.cmake)
file(WRITE ${_echo_fixture}
  "if(DEFINED test_can_echo_rtt_TESTS)\n"
  "  set_tests_properties(\${test_can_echo_rtt_TESTS} PROPERTIES\n"
  "    FIXTURES_SETUP hil_echo_baseline RUN_SERIAL TRUE)\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_echo_fixture})
