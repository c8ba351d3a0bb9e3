# Frame dictionary, E2E Profile 1, signal codec, candump log lines (pure; ground tools link it).
spinhold_fsw_library(spinhold_fsw_can
  SOURCES crc8.cpp e2e_p01.cpp signal.cpp dictionary.cpp candump.cpp
  DEPENDS spinhold_fsw_common)
