spinhold_gtest(test_fsw_hinf LABELS unit SOURCES test_controller.cpp LIBS spinhold_fsw_hinf)
