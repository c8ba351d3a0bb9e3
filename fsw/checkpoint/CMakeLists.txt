# Checkpoint of the flight task's learned state: fixed-size record, byte codec, CRC-32 (pure).
spinhold_fsw_library(spinhold_fsw_checkpoint SOURCES checkpoint.cpp DEPENDS spinhold_fsw_common)
