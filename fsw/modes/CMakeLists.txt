spinhold_fsw_library(spinhold_fsw_modes SOURCES faults.cpp modes.cpp)
