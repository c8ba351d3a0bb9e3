# bsp::SocketCanPort on real vcan0 (docs/sdd/bsp.md BSP-2x) and the candump lines against
# can-utils (docs/sdd/can.md CAN-23, CAN-24).
spinhold_gtest(test_hil_bsp_socketcan LABELS hil SOURCES test_socketcan.cpp test_candump_tools.cpp
  LIBS spinhold_bsp spinhold_fsw_can spinhold_candump spinhold_hil_echo)
target_compile_definitions(test_hil_bsp_socketcan PRIVATE
  SPINHOLD_HIL_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
