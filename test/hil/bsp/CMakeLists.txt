# bsp::SocketCanPort on real vcan0 (docs/sdd/bsp.md BSP-2x).
spinhold_gtest(test_hil_bsp_socketcan LABELS hil SOURCES test_socketcan.cpp
  LIBS spinhold_bsp spinhold_hil_echo)
