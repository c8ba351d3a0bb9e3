# Fixed-rate cycle scheduling with overrun skipping and cycle statistics (pure).
spinhold_fsw_library(spinhold_fsw_rategroup SOURCES rategroup.cpp)
