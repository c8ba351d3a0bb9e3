spinhold_fsw_library(spinhold_fsw_modes SOURCES actuator.cpp faults.cpp freshness.cpp modes.cpp
  DEPENDS spinhold_fsw_common)
