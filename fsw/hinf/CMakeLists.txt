# Flight runtime of the discrete H∞ loop-shaping controller (pure, fixed-size, no heap).
spinhold_fsw_library(spinhold_fsw_hinf SOURCES controller.cpp DEPENDS spinhold_fsw_common)
