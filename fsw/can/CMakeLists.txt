# Frame dictionary, E2E Profile 1, signal codec (pure; ground tools link it). The frame type is
# the board support's (bsp/can_frame.hpp, header only).
spinhold_fsw_library(spinhold_fsw_can
  SOURCES crc8.cpp e2e_p01.cpp signal.cpp dictionary.cpp
  DEPENDS spinhold_fsw_common)
