spinhold_fsw_library(spinhold_fsw_modes SOURCES faults.cpp freshness.cpp modes.cpp)
